# Build flags shared by every facies target, carried by an interface target instead of edits
# to CMAKE_CXX_FLAGS so that they never leak into dependencies or users' projects.
add_library(facies_flags INTERFACE)
target_compile_options(facies_flags INTERFACE -Wall -Wextra -Wpedantic)
# GCC 12 reports a false -Wrestrict on `"literal" + std::string` at -O2 (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(facies_flags INTERFACE -Wno-restrict)
endif()
if(FACIES_WERROR)
  target_compile_options(facies_flags INTERFACE -Werror)
endif()
if(FACIES_SANITIZE)
  target_compile_options(facies_flags INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(facies_flags INTERFACE -fsanitize=address,undefined)
endif()
if(FACIES_BUILD_FUZZERS)
  # Coverage instrumentation for libFuzzer in every facies target; the fuzzers add the driver.
  target_compile_options(facies_flags INTERFACE -fsanitize=fuzzer-no-link)
endif()
