# SPDX-License-Identifier: Apache-2.0
# python/tests/: the pytest suite, one ctest test per file (pytest's exit 5, nothing collected,
# fails like any other non-zero exit). Without the module they are registered as skipped.
#
# Under MPG_SANITIZE the module is built with ASan and UBSan and Debian's python3 (which is not)
# runs it with the sanitizer runtime preloaded, and libstdc++ with it (ASan intercepts C++
# exceptions only when libstdc++ is loaded before it starts). LeakSanitizer then checks every
# test for leaks at exit, except those allocated by the interpreter and NumPy themselves
# (lsan-python.supp): objects they hold until the process ends. Leaks of Python objects are
# checked in the Release build instead, by test_leaks.py.
file(GLOB MPG_PYTEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
set(MPG_PYTEST_ENV "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "MPGC=$<TARGET_FILE:mpgc>"
    "MPG_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1")
if(MPG_SANITIZE AND TARGET mpg_python)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE MPG_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6
                  OUTPUT_VARIABLE MPG_LIBSTDCXX OUTPUT_STRIP_TRAILING_WHITESPACE)
  get_filename_component(MPG_PYTHON_BINARY ${Python3_EXECUTABLE} REALPATH)
  get_filename_component(MPG_PYTHON_BINARY ${MPG_PYTHON_BINARY} NAME)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/lsan-python.supp
       "# What the interpreter and NumPy allocate and keep until exit (python/tests/CMakeLists.txt).\n"
       "leak:${MPG_PYTHON_BINARY}\nleak:_multiarray_umath\n")
  list(APPEND MPG_PYTEST_ENV "LD_PRELOAD=${MPG_LIBASAN} ${MPG_LIBSTDCXX}" "MPG_SANITIZED=1"
       "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_BINARY_DIR}/lsan-python.supp:print_suppressions=0:malloc_context_size=4")
endif()
foreach(f IN LISTS MPG_PYTEST_FILES)
  get_filename_component(name ${f} NAME_WE)
  if(NOT TARGET mpg_python)
    add_test(NAME python:${name} COMMAND ${CMAKE_COMMAND} -E echo
             "skipped: the Python module is not built (python3-dev, pybind11-dev)")
    set_tests_properties(python:${name} PROPERTIES SKIP_REGULAR_EXPRESSION "skipped:")
    continue()
  endif()
  add_test(NAME python:${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${f}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python:${name} PROPERTIES TIMEOUT 600 ENVIRONMENT "${MPG_PYTEST_ENV}")
endforeach()
