add_executable(facies
  main.cc
  commands/animation_output.cc
  commands/animate.cc
  commands/common.cc
  commands/convert.cc
  commands/head.cc
  commands/info.cc
  commands/pose.cc
  commands/progress.cc
  commands/rig.cc
  commands/surface.cc
  commands/track.cc
  commands/rig_common.cc)
# The verbs of the optional modules: each file is built where every module it calls is, and
# main.cc registers its verbs under the same FACIES_WITH_* conditions (the others are listed
# in `facies --help` with the options that bring them back).
if(FACIES_WITH_SPEECH)
  target_sources(facies PRIVATE
    commands/voices.cc)
endif()
if(FACIES_WITH_RENDER)
  target_sources(facies PRIVATE
    commands/render.cc)
endif()
if(FACIES_WITH_SPEECH AND FACIES_WITH_RENDER)
  target_sources(facies PRIVATE
    commands/say.cc)
endif()
if(FACIES_WITH_RENDER AND FACIES_WITH_CALIBRATE)
  target_sources(facies PRIVATE
    commands/sheet.cc)
endif()
if(FACIES_WITH_CAPTURE)
  target_sources(facies PRIVATE
    commands/capture.cc)
endif()
if(FACIES_WITH_LIVE)
  target_sources(facies PRIVATE
    commands/live.cc)
endif()
# facies studio (studio/: the server, one concept a file; the page is data/studio).
# It speaks (Say panel) and exports videos, so it needs speech and render too.
set(FACIES_HAS_STUDIO OFF)
if(FACIES_WITH_STUDIO AND FACIES_WITH_SPEECH AND FACIES_WITH_RENDER)
  set(FACIES_HAS_STUDIO ON)
  target_sources(facies PRIVATE
    commands/studio.cc
    studio/project_dir.cc
    studio/request_guard.cc
    studio/studio_face.cc
    studio/studio_head.cc
    studio/studio_server.cc
    studio/studio_speech.cc
    studio/studio_timeline.cc)
  if(FACIES_WITH_CAPTURE)  # the Capture panel
    target_sources(facies PRIVATE studio/studio_capture.cc)
  endif()
  target_link_libraries(facies PRIVATE PkgConfig::HTTPLIB)
  target_compile_definitions(facies PRIVATE FACIES_THREE_JS_DIR="${FACIES_THREE_JS_DIR}")
endif()
set(FACIES_HAS_STUDIO ${FACIES_HAS_STUDIO} PARENT_SCOPE)  # tests/CMakeLists.txt: the studio tests
target_include_directories(facies PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The verbs compile as three unity files: each of the 18 sources instantiates much the same of
# CLI11, nlohmann-json and Eigen, 5-6 CPU-seconds of GCC at -O3 apiece (about 100 of the ~350
# of the demo's first build); the three batches take 27-30 (15 as one file, which would leave a
# core idle). A verb file's file-local names must not clash with another's (anonymous
# namespaces do not separate them in one unity file); FACIES_CLI_UNITY_BUILD=OFF compiles them
# one by one.
option(FACIES_CLI_UNITY_BUILD "Compile the CLI's sources as a few unity files" ON)
set_target_properties(facies PROPERTIES UNITY_BUILD ${FACIES_CLI_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 6)
target_link_libraries(facies PRIVATE facies::facies CLI11::CLI11 nlohmann_json::nlohmann_json facies_flags)
# facies::facies leaves speech out (GPL-3.0 through espeak-ng): the CLI links it by name.
if(FACIES_WITH_SPEECH)
  target_link_libraries(facies PRIVATE facies::speech)
endif()
if(FACIES_WITH_LIVE)
  target_link_libraries(facies PRIVATE facies::live)
endif()
target_compile_definitions(facies PRIVATE FACIES_VERSION="${PROJECT_VERSION}"
  FACIES_WITH_SPEECH=$<BOOL:${FACIES_WITH_SPEECH}>
  FACIES_WITH_RENDER=$<BOOL:${FACIES_WITH_RENDER}>
  FACIES_WITH_CAPTURE=$<BOOL:${FACIES_WITH_CAPTURE}>
  FACIES_WITH_LIVE=$<BOOL:${FACIES_WITH_LIVE}>
  FACIES_WITH_CALIBRATE=$<BOOL:${FACIES_WITH_CALIBRATE}>
  FACIES_WITH_STUDIO=$<BOOL:${FACIES_HAS_STUDIO}>)
# Component cli: the Debian package (cmake/FaciesPackage.cmake) holds it and its data.
install(TARGETS facies COMPONENT cli)
