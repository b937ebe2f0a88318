# The Python package `facies` (docs/python.md): the extension module _facies (pybind11) over the
# library's facade, and the pure-Python package around it, laid out in the build tree as
# build/python/facies/ so that PYTHONPATH=build/python imports it without installing.
if(NOT FACIES_PYTHON_AVAILABLE)
  message(FATAL_ERROR "FACIES_PYTHON needs an interpreter with NumPy, its headers and pybind11 "
    "(Debian: python3-dev python3-numpy pybind11-dev), or -DFACIES_PYTHON=OFF")
endif()

set(package_dir ${CMAKE_BINARY_DIR}/python/facies)
set(sources src/module.cc src/core.cc src/rig.cc src/anim.cc src/mocap.cc src/physics.cc)
set(modules facies::core facies::model facies::rig facies::anim facies::physics facies::mocap)
if(FACIES_WITH_SPEECH)
  list(APPEND sources src/speech.cc)
  list(APPEND modules facies::speech)
endif()
if(FACIES_WITH_RENDER)
  list(APPEND sources src/render.cc)
  list(APPEND modules facies::render)
endif()
if(FACIES_WITH_CAPTURE)
  list(APPEND sources src/capture.cc)
  list(APPEND modules facies::capture facies::calibrate)
endif()

# NO_EXTRAS: no link-time optimisation of the whole library into the module (minutes of
# linking for nothing measurable: the per-call work is in the library).
pybind11_add_module(facies_python MODULE NO_EXTRAS ${sources})
set_target_properties(facies_python PROPERTIES OUTPUT_NAME _facies
  LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(facies_python PRIVATE ${modules} facies_flags)
target_compile_definitions(facies_python PRIVATE
  FACIES_VERSION="${PROJECT_VERSION}"
  FACIES_WITH_SPEECH=$<BOOL:${FACIES_WITH_SPEECH}>
  FACIES_WITH_RENDER=$<BOOL:${FACIES_WITH_RENDER}>
  FACIES_WITH_CAPTURE=$<BOOL:${FACIES_WITH_CAPTURE}>
  FACIES_WITH_CALIBRATE=$<BOOL:${FACIES_WITH_CALIBRATE}>)

# The pure-Python part and the type stubs, copied beside the module.
set(package_files __init__.py py.typed)
set(copied)
foreach(file IN LISTS package_files)
  add_custom_command(OUTPUT ${package_dir}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/facies/${file} ${package_dir}/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/facies/${file})
  list(APPEND copied ${package_dir}/${file})
endforeach()
# The stubs are generated from the built module's signatures and docstrings (stubgen.py), so
# they cannot drift from it; python/facies/_facies.pyi is the committed copy that tests check.
add_custom_command(OUTPUT ${package_dir}/_facies.pyi
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python
    FACIES_DATA_DIR=${PROJECT_SOURCE_DIR}/data
    ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/stubgen.py ${package_dir}/_facies.pyi
  DEPENDS facies_python ${CMAKE_CURRENT_SOURCE_DIR}/stubgen.py ${copied})
add_custom_target(facies_python_package ALL DEPENDS ${copied} ${package_dir}/_facies.pyi)

# cmake --install: into the interpreter's site-packages (its platlib), or FACIES_PYTHON_INSTALL_DIR
# (relative: under the install prefix). A platlib under the prefix (Debian's
# /usr/local/lib/python3.11/dist-packages for /usr/local) is kept relative to it, so that
# `cmake --install --prefix DIR` stays in DIR.
if(NOT DEFINED FACIES_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
    OUTPUT_VARIABLE _facies_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
  string(FIND "${_facies_platlib}/" "${CMAKE_INSTALL_PREFIX}/" _facies_at)
  if(_facies_at EQUAL 0)
    file(RELATIVE_PATH _facies_platlib "${CMAKE_INSTALL_PREFIX}" "${_facies_platlib}")
  endif()
  set(FACIES_PYTHON_INSTALL_DIR "${_facies_platlib}" CACHE PATH
    "Where cmake --install puts the facies Python package (relative: under the prefix)")
endif()
install(TARGETS facies_python LIBRARY DESTINATION ${FACIES_PYTHON_INSTALL_DIR}/facies)
install(FILES ${copied} ${package_dir}/_facies.pyi DESTINATION ${FACIES_PYTHON_INSTALL_DIR}/facies)

if(FACIES_BUILD_TESTS)
  # The C++ side of the bit-for-bit comparisons: the same calls through the library alone.
  add_executable(python_reference ${PROJECT_SOURCE_DIR}/tests/python/reference.cc)
  target_link_libraries(python_reference PRIVATE facies::rig facies::anim facies::model facies_flags)
  if(FACIES_WITH_SPEECH)
    target_link_libraries(python_reference PRIVATE facies::speech)
    target_compile_definitions(python_reference PRIVATE FACIES_WITH_SPEECH=1)
  endif()
  add_test(NAME python.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(python.pytest PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FACIES_DATA_DIR=${PROJECT_SOURCE_DIR}/data;FACIES_PY_REFERENCE=$<TARGET_FILE:python_reference>;FACIES_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
  add_dependencies(facies_python_package python_reference)
endif()
