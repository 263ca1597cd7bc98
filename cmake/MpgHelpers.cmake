# SPDX-License-Identifier: Apache-2.0
# Build helpers shared by every layer: warnings, sanitizers, library and test registration.
include(GNUInstallDirs)

# Applies the project's warning and sanitizer flags to TARGET.
function(mpg_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  if(MPG_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(MPG_SANITIZE)
    # -Wno-maybe-uninitialized: under ASan instrumentation at -O1, GCC 12 reports false
    # maybe-uninitialized warnings inside libstdc++'s std::regex (GCC bug 105562); the Release
    # build keeps the warning as an error.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined
                                             -Wno-maybe-uninitialized)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(MPG_FUZZ)  # coverage for libFuzzer, and the sanitizers that turn bugs into crashes
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                                             -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# Header-only packages: a library that uses one privately needs it to compile, not to link, so
# it stays out of the installed CMake package (find_package(mpg) does not look for PEGTL or
# nlohmann_json, and libmpg-dev does not depend on them).
set(MPG_HEADER_ONLY_DEPS taocpp::pegtl nlohmann_json::nlohmann_json Eigen3::Eigen)

# mpg_add_library(NAME SOURCES... [DEPS targets...] [PRIVATE_DEPS targets...] [INTERNAL]) defines
# mpg_NAME with the alias mpg::NAME. INTERNAL: a test or benchmark fixture, not installed.
function(mpg_add_library name)
  cmake_parse_arguments(ARG "INTERNAL" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(mpg_${name} STATIC ${ARG_SOURCES})
  add_library(mpg::${name} ALIAS mpg_${name})
  set_property(GLOBAL APPEND PROPERTY MPG_LIBRARIES ${name})
  target_include_directories(mpg_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
  set(private "")
  foreach(dep IN LISTS ARG_PRIVATE_DEPS)
    if(dep IN_LIST MPG_HEADER_ONLY_DEPS)
      list(APPEND private $<BUILD_INTERFACE:${dep}>)
    else()
      list(APPEND private ${dep})
    endif()
  endforeach()
  target_link_libraries(mpg_${name} PUBLIC ${ARG_DEPS} PRIVATE ${private})
  mpg_target_options(mpg_${name})
  # Position-independent, so that the Python module (a shared object) can link it.
  set_target_properties(mpg_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name})
  if(ARG_INTERNAL)
    return()
  endif()
  # Installed as mpg::NAME (libmpg-dev); its public headers are the list of cmake/MpgInstall.cmake.
  target_include_directories(mpg_${name} PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/mpg>)
  install(TARGETS mpg_${name} EXPORT mpgTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          COMPONENT dev)
endfunction()

# add_mpg_test(NAME SOURCES... [DEPS targets...]) builds one Catch2 test binary and registers
# every test case in it with CTest. Under MPG_SANITIZE the cases tagged [quality] are not
# registered: they measure rates and distributions over many runs of code that other cases
# take under the sanitizers too (the MCMC's chi-square tests, the suite-wide names, outliers and
# nested-rows checks), and run 5-15 times slower there. The Release build runs them all; the
# sanitizer build's binaries still run them by hand (`induce_test '[quality]'`,
# `suite_test '[quality]'`).
function(add_mpg_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} mpg_catch_main)
  target_compile_definitions(${name} PRIVATE MPG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mpg_target_options(${name})
  set(spec "")
  if(MPG_SANITIZE)
    set(spec TEST_SPEC "~[quality]")
  endif()
  catch_discover_tests(${name} TEST_PREFIX "${name}:" ${spec} PROPERTIES TIMEOUT 300)
endfunction()

# mpg_write_link_graph(FILE) writes the mpg targets each library (and mpgc, and the Python
# module) links directly, public or private, one "target: deps…" line each, sorted: the graph
# that docs/architecture.md draws and the architecture:links test compares with it.
function(mpg_write_link_graph file)
  get_property(libraries GLOBAL PROPERTY MPG_LIBRARIES)
  set(lines "")
  foreach(entry ${libraries} mpgc python)
    set(target mpg_${entry})
    if(entry STREQUAL "mpgc")
      set(target mpgc)
    endif()
    if(NOT TARGET ${target})
      continue()
    endif()
    get_target_property(links ${target} LINK_LIBRARIES)
    set(deps "")
    foreach(link ${links})
      if(link MATCHES "^mpg::(.+)$")
        list(APPEND deps ${CMAKE_MATCH_1})
      endif()
    endforeach()
    list(REMOVE_DUPLICATES deps)
    list(SORT deps)
    list(JOIN deps " " deps)
    list(APPEND lines "${entry}: ${deps}")
  endforeach()
  list(SORT lines)
  list(JOIN lines "\n" text)
  file(WRITE ${file} "${text}\n")
endfunction()
