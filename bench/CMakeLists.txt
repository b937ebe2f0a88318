facies_add_benchmark(NAME io SOURCES core/io_bench.cc DEPS facies::model tinyobjloader::tinyobjloader)
facies_add_benchmark(NAME deform SOURCES rig/deform_bench.cc DEPS facies::rig)
facies_add_benchmark(NAME timeline SOURCES anim/timeline_bench.cc DEPS facies::anim)
facies_add_benchmark(NAME mocap SOURCES mocap/solve_bench.cc DEPS facies::mocap facies::model)
facies_add_benchmark(NAME physics SOURCES physics/tissue_bench.cc DEPS facies::physics facies::model)
if(FACIES_WITH_RENDER)
facies_add_benchmark(NAME render SOURCES render/render_bench.cc DEPS facies::render facies::model)
facies_add_benchmark(NAME video SOURCES render/video_bench.cc DEPS facies::render facies::model)
if(FACIES_WITH_SPEECH)  # it also times `facies say` end to end
  target_compile_definitions(video_bench PRIVATE FACIES_CLI_PATH="$<TARGET_FILE:facies>")
  add_dependencies(video_bench facies)
endif()
endif()
if(FACIES_WITH_SPEECH AND FACIES_WITH_RENDER)  # it also times `facies say`
facies_add_benchmark(NAME speech SOURCES speech/speech_bench.cc DEPS facies::speech facies::model)
target_compile_definitions(speech_bench PRIVATE FACIES_CLI_PATH="$<TARGET_FILE:facies>")
add_dependencies(speech_bench facies)
endif()
# Lip-sync accuracy against Rhubarb Lip Sync (FACIES_RHUBARB=its binary); prints a table, not
# a Google Benchmark. Its scoring is the tests' (tests/support/lipsync_eval.h).
if(FACIES_WITH_SPEECH AND TARGET facies_lipsync_test_support)
add_executable(lipsync_compare speech/lipsync_compare.cc)
target_link_libraries(lipsync_compare PRIVATE facies_lipsync_test_support
  facies_rig_test_support facies::speech facies_flags)
endif()
# facies live: latency, audio against face over a 60 s session, Live Link's bit rate against
# H.264 of the same clip (it runs `facies say` to MP4 for that).
if(FACIES_WITH_LIVE AND FACIES_WITH_RENDER)
facies_add_benchmark(NAME live SOURCES live/live_bench.cc
  DEPS facies::live facies::model Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(live_bench PRIVATE FACIES_CLI_PATH="$<TARGET_FILE:facies>")
add_dependencies(live_bench facies)
endif()
if(FACIES_WITH_CAPTURE)
facies_add_benchmark(NAME triangulate SOURCES capture/triangulate_bench.cc DEPS facies::capture)
endif()
facies_add_benchmark(NAME model SOURCES model/model_bench.cc DEPS facies::model)
# OpenCASCADE, where installed, is the outside baseline for NURBS evaluation (bench only).
find_package(OpenCASCADE CONFIG QUIET COMPONENTS FoundationClasses ModelingData)
if(OpenCASCADE_FOUND)
  target_link_libraries(model_bench PRIVATE TKernel TKMath TKG3d TKGeomBase)
  target_include_directories(model_bench SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  target_compile_definitions(model_bench PRIVATE FACIES_HAVE_OCCT)
endif()
# VTK, where installed, is the outside baseline for marching cubes (bench only; scripts/deps
# does not install it: libvtk9-dev brings some 200 packages).
find_package(VTK QUIET COMPONENTS CommonCore CommonDataModel FiltersCore)
if(VTK_FOUND)
  target_sources(model_bench PRIVATE model/vtk_baseline.cc)
  # VTK 9.1's headers are not valid C++20: that one file is C++17 (GCC takes the last -std).
  set_source_files_properties(model/vtk_baseline.cc PROPERTIES COMPILE_OPTIONS "-std=c++17")
  target_link_libraries(model_bench PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore)
  target_compile_definitions(model_bench PRIVATE FACIES_HAVE_VTK)
  vtk_module_autoinit(TARGETS model_bench MODULES VTK::CommonCore VTK::CommonDataModel
                      VTK::FiltersCore)
endif()
