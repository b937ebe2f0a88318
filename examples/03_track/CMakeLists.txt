# Builds inside the facies tree, or on its own against an installed facies:
#   cmake -S examples/03_track -B build-example -DCMAKE_PREFIX_PATH=<facies prefix>
cmake_minimum_required(VERSION 3.25)
project(facies_example_track LANGUAGES CXX)
if(NOT TARGET facies::mocap)
  find_package(facies 0.1 REQUIRED)
endif()
add_executable(03_track main.cc)
target_compile_features(03_track PRIVATE cxx_std_20)
target_link_libraries(03_track PRIVATE facies::mocap facies::model)
if(FACIES_BUILD_TESTS)
  # In the facies tree: the example runs as a test and must write its take and its animation.
  add_test(NAME examples.Track COMMAND ${CMAKE_COMMAND} -E chdir ${CMAKE_CURRENT_BINARY_DIR}
    $<TARGET_FILE:03_track>)
  set_tests_properties(examples.Track PROPERTIES
    PASS_REGULAR_EXPRESSION "wrote smile.c3d.*wrote smile.glb")
endif()
