cmake_minimum_required(VERSION 3.25)
project(facies VERSION 0.1.0 DESCRIPTION "Facial animation engine" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FACIES_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FACIES_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FACIES_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FACIES_BUILD_EXAMPLES "Build the example programs" ON)
option(FACIES_BUILD_FUZZERS "Build libFuzzer targets for the readers (needs clang)" OFF)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(FaciesDependencies)
include(FaciesFlags)
include(FaciesLibrary)

# Where the library finds its built-in assets: the source tree while developing, the
# installed share/facies otherwise (see src/core/data_dir.cc).
set(FACIES_SOURCE_DATA_DIR "${PROJECT_SOURCE_DIR}/data")
set(FACIES_INSTALL_DATA_DIR "${CMAKE_INSTALL_FULL_DATADIR}/facies")

add_subdirectory(src/core)
add_subdirectory(src/model)
add_subdirectory(src/rig)
add_subdirectory(src/anim)
add_subdirectory(src/render)
add_subdirectory(src/speech)
add_subdirectory(src/capture)
add_subdirectory(src/calibrate)

# The umbrella target that users link: facies::facies.
add_library(facies_facies INTERFACE)
add_library(facies::facies ALIAS facies_facies)
set_target_properties(facies_facies PROPERTIES EXPORT_NAME facies)
target_link_libraries(facies_facies INTERFACE facies::core facies::model facies::rig facies::anim facies::render facies::speech facies::capture facies::calibrate)
install(TARGETS facies_facies EXPORT faciesTargets)

add_subdirectory(apps/facies)
add_subdirectory(tools)

if(FACIES_BUILD_TESTS)
  include(FaciesTest)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FACIES_BUILD_BENCHMARKS)
  include(FaciesBenchmark)
  add_subdirectory(bench)
endif()
if(FACIES_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(FACIES_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

include(FaciesInstall)
