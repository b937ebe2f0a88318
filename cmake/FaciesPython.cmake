# Finds what the Python package needs (python/, docs/python.md): an interpreter that has NumPy,
# its development headers, and pybind11 (Debian: python3-dev, python3-numpy, pybind11-dev).
# Sets FACIES_PYTHON_AVAILABLE, the default of the FACIES_PYTHON option.
set(FACIES_PYTHON_AVAILABLE OFF)
if(NOT DEFINED Python3_EXECUTABLE)
  # The first `python3` on PATH may be one without NumPy (a pyenv or virtualenv shim): take the
  # first candidate that imports it, the system interpreter last.
  find_program(_facies_path_python NAMES python3 NO_CACHE)
  foreach(_candidate IN ITEMS "${_facies_path_python}" /usr/bin/python3)
    if(_candidate AND EXISTS "${_candidate}")
      execute_process(COMMAND "${_candidate}" -c "import numpy"
        RESULT_VARIABLE _facies_numpy_result OUTPUT_QUIET ERROR_QUIET)
      if(_facies_numpy_result EQUAL 0)
        set(Python3_EXECUTABLE "${_candidate}" CACHE FILEPATH "The Python of the facies package")
        break()
      endif()
    endif()
  endforeach()
endif()
find_package(Python3 3.9 QUIET COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(FACIES_PYTHON_AVAILABLE ON)
  endif()
endif()
