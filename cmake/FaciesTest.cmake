# facies_add_test(NAME <name> SOURCES ... [DEPS ...] [LABELS ...])
# One GoogleTest executable; CTest lists each of its tests (discovered when CTest runs).
find_package(GTest REQUIRED)
include(GoogleTest)

function(facies_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS;LABELS" ${ARGN})
  set(target ${ARG_NAME}_test)
  add_executable(${target} ${ARG_SOURCES})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main facies_flags)
  target_compile_definitions(${target} PRIVATE
    FACIES_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    FACIES_CLI_PATH="$<TARGET_FILE:facies>")
  set(properties ENVIRONMENT "FACIES_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
  if(ARG_LABELS)
    list(APPEND properties LABELS "${ARG_LABELS}")
  endif()
  gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST PROPERTIES ${properties})
endfunction()
