# SPDX-License-Identifier: Apache-2.0
# A project that uses an installed mpg through find_package (tests/install/run.sh builds it).
cmake_minimum_required(VERSION 3.25)
project(mpg_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(mpg 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mpg::frontend mpg::stdlib mpg::grammar mpg::report)
