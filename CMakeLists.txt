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
option(FACIES_WERROR "Treat compiler warnings as errors (CI turns it on: .ci/run)" OFF)
option(FACIES_CCACHE "Compile through ccache where it is installed" ON)
# The libraries' sources compiled a few at a time in unity files (cmake/FaciesLibrary.cmake):
# about half the CPU time of a first build, which the demo waits for. A source's file-local
# names must then not clash with another's of its library (anonymous namespaces do not
# separate them in one unity file).
option(FACIES_UNITY_BUILD "Compile each library's sources as a few unity files" ON)
# ccache where installed and no launcher was chosen: a new build folder, or a build after a
# branch switch, compiles only what the cache has not seen.
if(FACIES_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(FACIES_CCACHE_PROGRAM ccache)
  if(FACIES_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER "${FACIES_CCACHE_PROGRAM}")
  endif()
endif()
# The optional modules, each with the dependencies only it needs: turn one off to build without
# them (docs/architecture.md, "Optional modules"). core, model, rig, anim, physics and mocap
# are always built.
option(FACIES_WITH_SPEECH "Build the speech module (espeak-ng, libsndfile, libsamplerate, PocketSphinx; GPL)" ON)
option(FACIES_WITH_RENDER "Build the render module (EGL, libepoxy)" ON)
option(FACIES_WITH_CAPTURE "Build the capture and calibrate modules (Ceres)" ON)
# facies studio, the web front end (apps/facies/studio): cpp-httplib and three.js (libjs-three).
option(FACIES_WITH_STUDIO "Build facies studio (cpp-httplib, libjs-three)" ON)
# calibrate follows capture: the option is there to drop a dependency, and the two are the
# modules that need Ceres, so a switch of its own would drop nothing.
set(FACIES_WITH_CALIBRATE ${FACIES_WITH_CAPTURE})
# live (facies live: streaming a face in real time) speaks through speech, so it is on where
# speech is; it adds Boost.Asio/Beast (headers) and liblo.
include(CMakeDependentOption)
cmake_dependent_option(FACIES_WITH_LIVE "Build the live module (Boost.Beast, liblo)" ON
  "FACIES_WITH_SPEECH" OFF)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(FaciesDependencies)
include(FaciesFlags)
include(FaciesLibrary)
# The Python package (python/, docs/python.md): on by default where pybind11, NumPy and the
# Python headers are found (cmake/FaciesPython.cmake), off under the sanitizers (an
# instrumented module does not load into a plain interpreter).
include(FaciesPython)
if(FACIES_SANITIZE)
  set(FACIES_PYTHON_AVAILABLE OFF)
endif()
option(FACIES_PYTHON "Build the Python package (pybind11, NumPy)" ${FACIES_PYTHON_AVAILABLE})

# Where the library finds its built-in assets: the source tree while developing, the
# installed share/facies otherwise (see src/core/data_dir.cc).
set(FACIES_SOURCE_DATA_DIR "${PROJECT_SOURCE_DIR}/data")
set(FACIES_INSTALL_DATA_DIR "${CMAKE_INSTALL_FULL_DATADIR}/facies")

add_subdirectory(src/core)
add_subdirectory(src/model)
add_subdirectory(src/rig)
add_subdirectory(src/anim)
add_subdirectory(src/physics)
add_subdirectory(src/mocap)
if(FACIES_WITH_RENDER)
  add_subdirectory(src/render)
endif()
if(FACIES_WITH_SPEECH)
  add_subdirectory(src/speech)
endif()
if(FACIES_WITH_CAPTURE)
  add_subdirectory(src/capture)
endif()
if(FACIES_WITH_CALIBRATE)
  add_subdirectory(src/calibrate)
endif()
if(FACIES_WITH_LIVE)
  add_subdirectory(src/live)
endif()
# The modules this build has, in the order they were added (facies_add_library records them).
get_property(FACIES_MODULES GLOBAL PROPERTY FACIES_MODULES)

# The umbrella target that users link: facies::facies, every built module but speech (and live,
# which uses it). speech links espeak-ng (GPL-3.0), so a program takes it in only by linking
# facies::speech (or facies::live) itself.
set(facies_umbrella_modules ${FACIES_MODULES})
list(REMOVE_ITEM facies_umbrella_modules speech live)
list(TRANSFORM facies_umbrella_modules PREPEND facies::)
add_library(facies_facies INTERFACE)
add_library(facies::facies ALIAS facies_facies)
set_target_properties(facies_facies PROPERTIES EXPORT_NAME facies)
target_link_libraries(facies_facies INTERFACE ${facies_umbrella_modules})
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
if(FACIES_PYTHON)
  add_subdirectory(python)
endif()

include(FaciesInstall)
include(FaciesPackage)
