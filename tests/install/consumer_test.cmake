# Installs the build tree into a scratch prefix, builds examples/01_load_head against it with
# find_package(facies), and runs it: what a project using facies does.
# -DBUILD_DIR=<facies build> -DSOURCE_DIR=<facies source> -DWORK_DIR=<scratch folder>
# -DMODULES=<the built modules, comma-separated>: the install has these modules' headers and
# libraries and no others (a build with FACIES_WITH_*=OFF offers only what it built).
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix"
  RESULT_VARIABLE result OUTPUT_QUIET)
if(result)
  message(FATAL_ERROR "cmake --install failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/01_load_head" -B "${WORK_DIR}/build"
  -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release RESULT_VARIABLE result)
if(result)
  message(FATAL_ERROR "find_package(facies) from the installed prefix failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK_DIR}/build" RESULT_VARIABLE result)
if(result)
  message(FATAL_ERROR "building the example against the installed facies failed")
endif()
execute_process(COMMAND "${WORK_DIR}/build/01_load_head" WORKING_DIRECTORY "${WORK_DIR}"
  RESULT_VARIABLE result OUTPUT_VARIABLE output)
message("${output}")
if(result OR NOT output MATCHES "26719 vertices, [0-9]+ parts" OR NOT EXISTS "${WORK_DIR}/new_identity.obj")
  message(FATAL_ERROR "the example did not run as expected")
endif()
if(NOT EXISTS "${WORK_DIR}/prefix/share/facies/head.glb" OR NOT EXISTS "${WORK_DIR}/prefix/bin/facies")
  message(FATAL_ERROR "the install lacks the data or the CLI")
endif()
string(REPLACE "," ";" expected "${MODULES}")
list(SORT expected)
file(GLOB installed_headers LIST_DIRECTORIES true RELATIVE "${WORK_DIR}/prefix/include/facies"
  "${WORK_DIR}/prefix/include/facies/*")
list(SORT installed_headers)
file(GLOB_RECURSE installed_libraries "${WORK_DIR}/prefix/libfacies_*.a")
list(TRANSFORM installed_libraries REPLACE ".*/libfacies_(.*)\\.a$" "\\1")
list(SORT installed_libraries)
if(NOT installed_headers STREQUAL expected OR NOT installed_libraries STREQUAL expected)
  message(FATAL_ERROR "the install has the headers of '${installed_headers}' and the libraries "
    "of '${installed_libraries}', expected those of the built modules, '${expected}'")
endif()
# The Python package, when built, goes under the prefix too (never into the system's
# site-packages from a --prefix install), and imports from there.
load_cache("${BUILD_DIR}" READ_WITH_PREFIX build_ FACIES_PYTHON Python3_EXECUTABLE)
if(build_FACIES_PYTHON)
  file(GLOB_RECURSE package "${WORK_DIR}/prefix/lib/__init__.py")
  list(FILTER package INCLUDE REGEX "/facies/__init__\\.py$")
  if(NOT package)
    message(FATAL_ERROR "the install lacks the Python package under ${WORK_DIR}/prefix/lib")
  endif()
  get_filename_component(site "${package}" DIRECTORY)
  get_filename_component(site "${site}" DIRECTORY)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${site}"
    "FACIES_DATA_DIR=${WORK_DIR}/prefix/share/facies" "${build_Python3_EXECUTABLE}" -c
    "import facies; print(facies.default_rig().deform({}).shape)"
    RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE errors)
  if(result OR NOT output MATCHES "26719, 3")
    message(FATAL_ERROR "the installed Python package does not import: ${output}${errors}")
  endif()
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
