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
target_include_directories(facies PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(facies PRIVATE facies::facies CLI11::CLI11 nlohmann_json::nlohmann_json facies_flags)
# facies::facies leaves speech out (GPL-3.0 through espeak-ng): the CLI links it by name.
if(FACIES_WITH_SPEECH)
  target_link_libraries(facies PRIVATE facies::speech)
endif()
target_compile_definitions(facies PRIVATE FACIES_VERSION="${PROJECT_VERSION}"
  FACIES_WITH_SPEECH=$<BOOL:${FACIES_WITH_SPEECH}>
  FACIES_WITH_RENDER=$<BOOL:${FACIES_WITH_RENDER}>
  FACIES_WITH_CAPTURE=$<BOOL:${FACIES_WITH_CAPTURE}>
  FACIES_WITH_CALIBRATE=$<BOOL:${FACIES_WITH_CALIBRATE}>)
install(TARGETS facies)
