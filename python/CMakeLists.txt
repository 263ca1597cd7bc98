# SPDX-License-Identifier: Apache-2.0
# python/: the Python module `mpg` (pybind11), bindings over the mpg:: libraries only. Built when
# Debian's /usr/bin/python3 (with its headers) and pybind11 are found; tested by python/tests.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG)
endif()
set(MPG_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where the mpg package is installed, relative to the prefix (Debian's dist-packages)")

if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "mpg: the Python module is not built (python3-dev, pybind11-dev)")
  if(MPG_BUILD_TESTS)
    add_subdirectory(tests)
  endif()
  return()
endif()

pybind11_add_module(mpg_python MODULE NO_EXTRAS src/module.cpp src/program.cpp src/induce.cpp src/promp.cpp
                    src/run.cpp src/parse.cpp)
set_target_properties(mpg_python PROPERTIES OUTPUT_NAME _mpg
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/mpg)
target_link_libraries(mpg_python PRIVATE mpg::frontend mpg::stdlib mpg::runtime mpg::induce
                                         mpg::library_relation mpg::grammar mpg::promp mpg::ir
                                         TBB::tbb)
target_compile_definitions(mpg_python PRIVATE MPG_VERSION="${PROJECT_VERSION}")
mpg_target_options(mpg_python)

# The package next to the extension: build/python/mpg/{__init__.py, *.pyi, py.typed, _mpg*.so}.
set(MPG_PACKAGE_FILES __init__.py __init__.pyi promp.pyi py.typed)
foreach(f IN LISTS MPG_PACKAGE_FILES)
  configure_file(mpg/${f} ${PROJECT_BINARY_DIR}/python/mpg/${f} COPYONLY)
  list(APPEND MPG_PACKAGE_PATHS ${CMAKE_CURRENT_SOURCE_DIR}/mpg/${f})
endforeach()
# python3-mpg's Python dependency (cmake/MpgDeb.cmake): the extension is built for this
# interpreter's ABI (_mpg.cpython-XY-*.so), so the package needs exactly its minor version.
math(EXPR MPG_PYTHON_NEXT_MINOR "${Python3_VERSION_MINOR} + 1")
set(MPG_DEB_PYTHON_DEPENDS
    "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), python3 (<< ${Python3_VERSION_MAJOR}.${MPG_PYTHON_NEXT_MINOR}), python3-numpy"
    PARENT_SCOPE)
install(TARGETS mpg_python LIBRARY DESTINATION ${MPG_PYTHON_INSTALL_DIR}/mpg COMPONENT python)
install(FILES ${MPG_PACKAGE_PATHS} DESTINATION ${MPG_PYTHON_INSTALL_DIR}/mpg COMPONENT python)

if(MPG_BUILD_TESTS)
  add_subdirectory(tests)
endif()
