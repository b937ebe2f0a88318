# Builds inside the facies tree, or on its own against an installed facies:
#   cmake -S examples/02_say -B build-example -DCMAKE_PREFIX_PATH=<facies prefix>
# It links the speech module explicitly: espeak-ng is GPL, so facies::facies leaves it out.
cmake_minimum_required(VERSION 3.25)
project(facies_example_say LANGUAGES CXX)
if(NOT TARGET facies::speech)
  find_package(facies 0.1 REQUIRED)
endif()
add_executable(02_say main.cc)
target_compile_features(02_say PRIVATE cxx_std_20)
target_link_libraries(02_say PRIVATE facies::speech facies::model)
if(FACIES_BUILD_TESTS)
  # In the facies tree: the example runs as a test and must write both files.
  add_test(NAME examples.Say COMMAND ${CMAKE_COMMAND} -E chdir ${CMAKE_CURRENT_BINARY_DIR}
    $<TARGET_FILE:02_say>)
  set_tests_properties(examples.Say PROPERTIES PASS_REGULAR_EXPRESSION "wrote hello.glb\nwrote hello.wav")
endif()
