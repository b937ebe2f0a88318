add_library(facies_test_support STATIC support/test_meshes.cc support/ffprobe.cc)
target_include_directories(facies_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(facies_test_support PUBLIC facies::core PRIVATE facies_flags)

# The readers and writers, run again under the sanitizers by scripts/test (label io).
facies_add_test(NAME core_io
  SOURCES core/obj_test.cc core/ply_test.cc core/gltf_test.cc core/mesh_io_test.cc
    core/file_test.cc core/corrupt_input_test.cc core/json_fields_test.cc
  DEPS facies_test_support facies::core facies_internal nlohmann_json::nlohmann_json
  LABELS io)
# Every JSON format's error messages and version rule (docs/formats.md, "Reading rules"); it
# reads the speech and capture formats too.
if(FACIES_WITH_SPEECH AND FACIES_WITH_CAPTURE)
facies_add_test(NAME formats
  SOURCES formats/reading_rules_test.cc
  DEPS facies_test_support facies::rig facies::anim facies::speech facies::capture facies::model
  LABELS io)
endif()
facies_add_test(NAME core
  SOURCES core/mesh_test.cc core/geometry_test.cc core/kd_tree_test.cc core/roles_test.cc
  DEPS facies_test_support facies::core)
facies_add_test(NAME model
  SOURCES model/ict_head_test.cc model/morphable_head_test.cc model/nurbs_test.cc model/implicit_test.cc
    model/mesh_voxels_test.cc model/conformation_test.cc model/nurbs_fit_test.cc
    model/face_fit_test.cc
  DEPS facies_test_support facies::model facies::rig)
add_library(facies_cli_test_support STATIC support/cli.cc)
target_link_libraries(facies_cli_test_support PUBLIC facies_test_support PRIVATE facies_flags)
target_compile_definitions(facies_cli_test_support PRIVATE FACIES_CLI_PATH="$<TARGET_FILE:facies>")
facies_add_test(NAME cli
  SOURCES apps/cli_test.cc apps/regressions_test.cc
  DEPS facies_cli_test_support facies::model)
add_dependencies(cli_test facies)
target_compile_definitions(cli_test PRIVATE FACIES_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FACIES_WITH_SPEECH=$<BOOL:${FACIES_WITH_SPEECH}>
  FACIES_WITH_RENDER=$<BOOL:${FACIES_WITH_RENDER}>
  FACIES_WITH_CAPTURE=$<BOOL:${FACIES_WITH_CAPTURE}>)
# facies track and facies markers (performance-driven animation) as a user runs them.
facies_add_test(NAME track
  SOURCES apps/track_test.cc
  DEPS facies_cli_test_support facies_rig_test_support facies::mocap)
add_dependencies(track_test facies)

# cmake --install, then find_package(facies) from another project (examples/01_load_head).
string(REPLACE ";" "," built_modules "${FACIES_MODULES}")
add_test(NAME install.FindPackageConsumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${PROJECT_BINARY_DIR}/install-test -DMODULES=${built_modules} -P ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.cmake)
set_tests_properties(install.FindPackageConsumer PROPERTIES LABELS install
  ENVIRONMENT "FACIES_DATA_DIR=${PROJECT_SOURCE_DIR}/data")

add_library(facies_rig_test_support STATIC support/default_rig.cc)
target_link_libraries(facies_rig_test_support PUBLIC facies_test_support facies::rig PRIVATE facies_flags)
target_compile_definitions(facies_rig_test_support PRIVATE FACIES_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

facies_add_test(NAME rig
  SOURCES rig/muscle_models_test.cc rig/muscle_kinds_test.cc rig/rig_spec_test.cc rig/rig_test.cc
    rig/skin_stage_test.cc rig/expressions_test.cc rig/blendshapes_test.cc rig/pose_catalog_test.cc
  DEPS facies_rig_test_support nlohmann_json::nlohmann_json)

facies_add_test(NAME anim
  SOURCES anim/track_test.cc anim/timeline_test.cc anim/timeline_io_test.cc anim/export_test.cc anim/key_states_test.cc
    anim/animation_io_test.cc
  DEPS facies_rig_test_support facies::anim nlohmann_json::nlohmann_json)

# Motion capture: the take, landmark and marker-set readers (label io: run under the sanitizers
# too), and the solve.
facies_add_test(NAME mocap_io
  SOURCES mocap/marker_io_test.cc mocap/landmark_take_test.cc mocap/marker_set_test.cc
  DEPS facies_rig_test_support facies::mocap nlohmann_json::nlohmann_json
  LABELS io)
facies_add_test(NAME mocap
  SOURCES mocap/marker_solver_test.cc
  DEPS facies_rig_test_support facies::mocap facies::model)

if(FACIES_WITH_RENDER)
facies_add_test(NAME render
  SOURCES render/renderer_test.cc render/cpu_rasterizer_test.cc render/video_writer_test.cc render/animation_video_test.cc
    render/pose_sheet_test.cc render/appearance_test.cc
  DEPS facies_rig_test_support facies::render)
target_compile_definitions(render_test PRIVATE FACIES_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()

if(FACIES_WITH_SPEECH)
# Recordings with known timing, and lip-sync scored against it (support/lipsync_eval.h).
add_library(facies_lipsync_test_support STATIC support/lipsync_eval.cc)
target_link_libraries(facies_lipsync_test_support PUBLIC facies_test_support facies::speech
  facies::mocap PRIVATE facies_flags)
facies_add_test(NAME speech
  SOURCES speech/synthesizer_test.cc speech/visemes_test.cc speech/coarticulation_test.cc
    speech/alignment_test.cc speech/pauses_test.cc speech/spoken_scene_test.cc speech/ssml_test.cc speech/speak_test.cc
    speech/recognizer_test.cc
  DEPS facies_rig_test_support facies_lipsync_test_support facies::speech facies::model
    PkgConfig::ESPEAK)
facies_add_test(NAME lipsync
  SOURCES speech/lipsync_accuracy_test.cc
  DEPS facies_rig_test_support facies_lipsync_test_support)
endif()
if(FACIES_WITH_SPEECH AND FACIES_WITH_RENDER)  # the say verb (apps/facies/CMakeLists.txt)
facies_add_test(NAME say
  SOURCES apps/say_test.cc
  DEPS facies_cli_test_support facies::speech)
add_dependencies(say_test facies)
endif()

if(FACIES_WITH_CAPTURE)
add_library(facies_capture_test_support STATIC support/synthetic_capture.cc)
target_link_libraries(facies_capture_test_support PUBLIC facies_rig_test_support facies::capture PRIVATE facies_flags)
facies_add_test(NAME capture
  SOURCES capture/camera_test.cc capture/calibration_test.cc capture/point_triangulation_test.cc
    capture/bundle_adjustment_test.cc
  DEPS facies_capture_test_support)
endif()
if(FACIES_WITH_CAPTURE AND FACIES_WITH_RENDER)  # photos of the head to reconstruct it from
facies_add_test(NAME reconstruct
  SOURCES capture/reconstruct_test.cc
  DEPS facies_capture_test_support facies_cli_test_support facies::render nlohmann_json::nlohmann_json)
add_dependencies(reconstruct_test facies)
endif()

# The Debian package: cpack -G DEB, its fields and files, apt's check of its Depends, and its
# facies unpacked alone (the source tree hidden) saying hello (cmake/FaciesPackage.cmake).
if(FACIES_WITH_SPEECH AND FACIES_WITH_RENDER AND NOT FACIES_SANITIZE)  # say, and a plain binary
add_test(NAME package.Deb
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/deb_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(package.Deb PROPERTIES LABELS package)
endif()

# facies studio: its security from a plain HTTP client (Python's http.client), and the page in
# Debian's chromium through playwright-core (tests/studio/package-lock.json; scripts/test runs
# npm ci; exit 77 skips it where chromium or the package is missing).
if(FACIES_HAS_STUDIO)
add_test(NAME studio.Security
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/studio/security_test.py $<TARGET_FILE:facies>
    ${CMAKE_CURRENT_BINARY_DIR}/studio-security)
set_tests_properties(studio.Security PROPERTIES LABELS studio TIMEOUT 60
  ENVIRONMENT "FACIES_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
find_program(FACIES_NODE node)
if(FACIES_NODE)
add_test(NAME studio.Browser
  COMMAND ${FACIES_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/studio/browser_test.mjs $<TARGET_FILE:facies>
    ${CMAKE_CURRENT_BINARY_DIR}/studio-browser)
set_tests_properties(studio.Browser PROPERTIES LABELS studio TIMEOUT 120 SKIP_RETURN_CODE 77
  ENVIRONMENT "FACIES_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endif()
endif()

# The Khronos glTF validator on every kind of glTF/GLB the CLI writes (scripts/test installs it).
if(FACIES_WITH_SPEECH AND FACIES_WITH_RENDER AND FACIES_WITH_CAPTURE)  # say and reconstruct_test
add_test(NAME validate.GltfOutputs
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/validate/gltf_outputs.sh $<TARGET_FILE:facies> ${PROJECT_SOURCE_DIR}
    $<TARGET_FILE:reconstruct_test>)
set_tests_properties(validate.GltfOutputs PROPERTIES LABELS validate
  ENVIRONMENT "FACIES_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endif()

if(FACIES_WITH_CALIBRATE)
facies_add_test(NAME calibrate
  SOURCES calibrate/rig_calibration_test.cc calibrate/example_shapes_test.cc
    calibrate/expression_targets_test.cc
  DEPS facies_rig_test_support facies::calibrate facies::model)
target_compile_definitions(calibrate_test PRIVATE FACIES_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endif()

# Every public header of the built modules compiles on its own: a generated .cc per header
# that includes only it (twice, for its include guard), all linked into headers_test, whose one
# test lists them. A header that leans on what its includer happened to include first fails
# the build. The headers are globbed, not listed: the check is for every header, including the
# one nobody remembered to add to a list.
set(header_checks)
set(header_names)
foreach(module IN LISTS FACIES_MODULES)
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
    ${PROJECT_SOURCE_DIR}/include/facies/${module}/*.h)
  foreach(header IN LISTS headers)
    string(MAKE_C_IDENTIFIER ${header} name)
    set(check ${CMAKE_CURRENT_BINARY_DIR}/header_checks/${name}.cc)
    file(CONFIGURE OUTPUT ${check} CONTENT "// Generated by tests/CMakeLists.txt: ${header} alone.
#include \"${header}\"
#include \"${header}\"

extern const char* const ${name};
const char* const ${name} = \"${header}\";
")
    list(APPEND header_checks ${check})
    list(APPEND header_names ${name})
  endforeach()
endforeach()
list(JOIN header_names ",\n    " header_list)
list(TRANSFORM header_names PREPEND "extern const char* const ")
list(JOIN header_names ";\n" header_declarations)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/header_checks/headers_test.cc CONTENT "\
// Generated by tests/CMakeLists.txt: the public headers, each compiled on its own.
#include <gtest/gtest.h>

${header_declarations};

TEST(Headers, EachCompilesOnItsOwn) {
  const char* const headers[] = {
    ${header_list}};
  for (const char* header : headers) EXPECT_STRNE(header, \"\");
  EXPECT_GT(sizeof headers / sizeof headers[0], 0u);
}
")
list(TRANSFORM FACIES_MODULES PREPEND facies:: OUTPUT_VARIABLE header_check_modules)
facies_add_test(NAME headers
  SOURCES ${CMAKE_CURRENT_BINARY_DIR}/header_checks/headers_test.cc ${header_checks}
  DEPS ${header_check_modules})

facies_add_test(NAME physics
  SOURCES physics/tissue_test.cc
  DEPS facies_rig_test_support facies::physics)

# facies live (live/): Live Link Face packets over UDP, the WebSocket, VMC over OSC (decoded by
# liblo's server side), barge-in, --from-livelink; loopback and ephemeral ports only.
if(FACIES_WITH_LIVE)
facies_add_test(NAME live
  SOURCES live/livelink_test.cc live/live_session_test.cc live/live_stream_test.cc
    live/live_cli_test.cc
  DEPS facies_cli_test_support facies_rig_test_support facies::live nlohmann_json::nlohmann_json
    Boost::headers PkgConfig::LIBLO Threads::Threads)
add_dependencies(live_test facies)
endif()
