# facies_add_benchmark(NAME <name> SOURCES ... [DEPS ...])
# A Google Benchmark program; each one measures its baseline in the same binary.
find_package(benchmark REQUIRED)

function(facies_add_benchmark)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  set(target ${ARG_NAME}_bench)
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} benchmark::benchmark facies_flags)
  target_compile_definitions(${target} PRIVATE FACIES_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endfunction()
