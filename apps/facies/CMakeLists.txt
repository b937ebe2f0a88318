add_executable(facies
  main.cc
  commands/animation_output.cc
  commands/animate.cc
  commands/capture.cc
  commands/common.cc
  commands/convert.cc
  commands/head.cc
  commands/info.cc
  commands/pose.cc
  commands/progress.cc
  commands/render.cc
  commands/rig.cc
  commands/say.cc
  commands/sheet.cc
  commands/surface.cc
  commands/voices.cc
  commands/rig_common.cc)
target_include_directories(facies PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(facies PRIVATE facies::facies CLI11::CLI11 nlohmann_json::nlohmann_json facies_flags)
target_compile_definitions(facies PRIVATE FACIES_VERSION="${PROJECT_VERSION}")
install(TARGETS facies)
