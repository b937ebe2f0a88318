# Builds inside the facies tree, or on its own against an installed facies:
#   cmake -S examples/01_load_head -B build-example -DCMAKE_PREFIX_PATH=<facies prefix>
cmake_minimum_required(VERSION 3.25)
project(facies_example_load_head LANGUAGES CXX)
if(NOT TARGET facies::facies)
  find_package(facies 0.1 REQUIRED)
endif()
add_executable(01_load_head main.cc)
target_compile_features(01_load_head PRIVATE cxx_std_20)
# Only the modules it calls (facies::facies would bring every built module but speech).
target_link_libraries(01_load_head PRIVATE facies::core facies::model)
