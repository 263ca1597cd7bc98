# SPDX-License-Identifier: Apache-2.0
# A project that uses an installed mpg through find_package (tests/install/run.sh builds it): the
# program of main.cpp, and every installed header compiled on its own (one translation unit
# each, so a public header that needs an internal one, or forgets an include, fails the build).
cmake_minimum_required(VERSION 3.25)
project(mpg_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(mpg 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mpg::frontend mpg::stdlib mpg::grammar mpg::report)

get_target_property(include_dirs mpg::ir INTERFACE_INCLUDE_DIRECTORIES)
list(GET include_dirs 0 mpg_include)
file(GLOB_RECURSE headers RELATIVE ${mpg_include} ${mpg_include}/*.hpp)
if(NOT headers)
  message(FATAL_ERROR "no headers under ${mpg_include}")
endif()
set(units "")
foreach(header IN LISTS headers)
  string(MAKE_C_IDENTIFIER ${header} unit)
  file(WRITE ${PROJECT_BINARY_DIR}/headers/${unit}.cpp "#include \"${header}\"\n")
  list(APPEND units ${PROJECT_BINARY_DIR}/headers/${unit}.cpp)
endforeach()
add_library(each_header OBJECT ${units})
# Warnings as errors in the installed headers too: they are included as -I, not -isystem.
set_target_properties(each_header PROPERTIES NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(each_header PRIVATE -Wall -Wextra -Werror)
target_link_libraries(each_header PRIVATE mpg::frontend mpg::stdlib mpg::grammar mpg::runtime
                                          mpg::report)
list(LENGTH headers count)
file(WRITE ${PROJECT_BINARY_DIR}/header_count.txt "${count}\n")
