add_library(facies_test_support STATIC support/test_meshes.cc)
target_include_directories(facies_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(facies_test_support PUBLIC facies::core PRIVATE facies_flags)

# The readers and writers, run again under the sanitizers by scripts/test (label io).
facies_add_test(NAME core_io
  SOURCES core/obj_test.cc core/ply_test.cc core/gltf_test.cc core/mesh_io_test.cc
    core/file_test.cc core/corrupt_input_test.cc
  DEPS facies_test_support facies::core nlohmann_json::nlohmann_json
  LABELS io)
facies_add_test(NAME core
  SOURCES core/mesh_test.cc core/geometry_test.cc core/kd_tree_test.cc core/roles_test.cc
  DEPS facies_test_support facies::core)
facies_add_test(NAME model
  SOURCES model/ict_head_test.cc model/morphable_head_test.cc model/nurbs_test.cc model/implicit_test.cc
    model/mesh_voxels_test.cc model/conformation_test.cc model/nurbs_fit_test.cc
  DEPS facies_test_support facies::model)
add_library(facies_cli_test_support STATIC support/cli.cc)
target_link_libraries(facies_cli_test_support PUBLIC facies_test_support PRIVATE facies_flags)
target_compile_definitions(facies_cli_test_support PRIVATE FACIES_CLI_PATH="$<TARGET_FILE:facies>")
facies_add_test(NAME cli
  SOURCES apps/cli_test.cc apps/regressions_test.cc
  DEPS facies_cli_test_support facies::model)
add_dependencies(cli_test facies)
target_compile_definitions(cli_test PRIVATE FACIES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# cmake --install, then find_package(facies) from another project (examples/01_load_head).
add_test(NAME install.FindPackageConsumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${PROJECT_BINARY_DIR}/install-test -P ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.cmake)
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

facies_add_test(NAME render
  SOURCES render/renderer_test.cc render/video_writer_test.cc render/animation_video_test.cc
    render/pose_sheet_test.cc render/appearance_test.cc
  DEPS facies_rig_test_support facies::render)
target_compile_definitions(render_test PRIVATE FACIES_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

facies_add_test(NAME speech
  SOURCES speech/synthesizer_test.cc speech/visemes_test.cc speech/coarticulation_test.cc
    speech/alignment_test.cc speech/spoken_scene_test.cc speech/ssml_test.cc speech/speak_test.cc
  DEPS facies_rig_test_support facies::speech facies::model PkgConfig::ESPEAK)
facies_add_test(NAME say
  SOURCES apps/say_test.cc
  DEPS facies_cli_test_support facies::speech)
add_dependencies(say_test facies)

add_library(facies_capture_test_support STATIC support/synthetic_capture.cc)
target_link_libraries(facies_capture_test_support PUBLIC facies_rig_test_support facies::capture PRIVATE facies_flags)
facies_add_test(NAME capture
  SOURCES capture/camera_test.cc capture/calibration_test.cc capture/point_triangulation_test.cc
    capture/bundle_adjustment_test.cc capture/face_fit_test.cc
  DEPS facies_capture_test_support)
facies_add_test(NAME reconstruct
  SOURCES capture/reconstruct_test.cc
  DEPS facies_capture_test_support facies_cli_test_support facies::render nlohmann_json::nlohmann_json)
add_dependencies(reconstruct_test facies)

# The Khronos glTF validator on every kind of glTF/GLB the CLI writes (scripts/test installs it).
add_test(NAME validate.GltfOutputs
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/validate/gltf_outputs.sh $<TARGET_FILE:facies> ${PROJECT_SOURCE_DIR}
    $<TARGET_FILE:reconstruct_test>)
set_tests_properties(validate.GltfOutputs PROPERTIES LABELS validate
  ENVIRONMENT "FACIES_DATA_DIR=${PROJECT_SOURCE_DIR}/data")

facies_add_test(NAME calibrate
  SOURCES calibrate/rig_calibration_test.cc calibrate/example_shapes_test.cc
    calibrate/expression_targets_test.cc
  DEPS facies_rig_test_support facies::calibrate facies::model)
target_compile_definitions(calibrate_test PRIVATE FACIES_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
