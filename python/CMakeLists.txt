# The Python module (pybind11, NumPy), built when both are found with the system Python.
# Not in sanitizer or fuzzing builds: a Python process would need their runtimes
# preloaded.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's Python, whose python3-numpy and pybind11-dev packages the module builds on
  # (not a Python of one's own earlier on PATH).
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT Python3_NumPy_FOUND OR NOT pybind11_FOUND)
  message(STATUS "snell: no Python module (needs python3-dev, python3-numpy and pybind11-dev)")
  return()
endif()
# NO_EXTRAS: no link-time optimization (its serial-compilation notes are warnings).
pybind11_add_module(snell_python MODULE NO_EXTRAS module.cpp)
set_target_properties(snell_python PROPERTIES OUTPUT_NAME snell
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(snell_python PRIVATE snell_lib)
message(STATUS "snell: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION})")
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
                RESULT_VARIABLE SNELL_NO_PYTEST OUTPUT_QUIET ERROR_QUIET)
if(SNELL_NO_PYTEST)
  message(STATUS "snell: pytest not found: the Python tests are not registered")
  return()
endif()
add_test(NAME Python.Module
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_snell.py)
set_tests_properties(Python.Module PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SNELL_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
  TIMEOUT 300)
