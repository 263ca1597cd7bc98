# SPDX-License-Identifier: Apache-2.0
# Installation (cmake --install, cpack): the public headers of MPG_PUBLIC_HEADERS with the mpg::
# libraries and a CMake package (find_package(mpg)), mpgc with its man pages (help2man), the
# Python module (python/CMakeLists.txt); and the three Debian packages that split them as Debian
# splits a library with a tool: mpgc, libmpg-dev, python3-mpg (docs/packaging.md). The version
# is project(mpg VERSION …), defined once.
include(CMakePackageConfigHelpers)

# The installed API, listed by hand: the entry point of each stage and what its declarations
# name, closed under #include (the consumer of the install test compiles each one on its own).
# Everything else (the parser's PEGTL rules, util/ with TBB's threads, the inducer's internals, the
# interpreter's machine, ide/ and the language server, the report's pages) stays in the tree.
# At most 30.
set(MPG_PUBLIC_HEADERS
    ir/source.hpp ir/diagnostics.hpp ir/expected.hpp ir/types.hpp ir/grammar.hpp ir/program.hpp
    ir/demos.hpp ir/dot.hpp ir/printer.hpp
    frontend/frontend.hpp stdlib/stdlib.hpp
    grammar/expected.hpp grammar/compiled_grammar.hpp grammar/earley.hpp grammar/corpus.hpp
    grammar/inside_outside.hpp grammar/sampler.hpp
    runtime/promp/expected.hpp runtime/promp/basis.hpp runtime/promp/promp.hpp
    runtime/promp/categories.hpp runtime/promp/library.hpp runtime/promp/learn.hpp
    runtime/value.hpp runtime/executable.hpp runtime/state.hpp runtime/runtime.hpp
    runtime/output.hpp runtime/trajectory.hpp
    report/plot.hpp)
list(LENGTH MPG_PUBLIC_HEADERS MPG_PUBLIC_HEADER_COUNT)
if(MPG_PUBLIC_HEADER_COUNT GREATER 30)
  message(FATAL_ERROR "${MPG_PUBLIC_HEADER_COUNT} public headers: the installed API is at most 30")
endif()
foreach(header IN LISTS MPG_PUBLIC_HEADERS)
  get_filename_component(dir ${header} DIRECTORY)
  install(FILES ${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mpg/${dir} COMPONENT dev)
endforeach()

set(MPG_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mpg)
install(EXPORT mpgTargets NAMESPACE mpg:: DESTINATION ${MPG_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/mpgConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/mpgConfig.cmake INSTALL_DESTINATION ${MPG_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mpgConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mpgConfig.cmake ${PROJECT_BINARY_DIR}/mpgConfigVersion.cmake
        DESTINATION ${MPG_CMAKE_DIR} COMPONENT dev)
# A plain `cmake --install` also gets the licence and the notes (component doc; no package has it:
# each package has its own copyright and changelogs, below).
install(FILES LICENSE README.md CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT doc)

# Man pages: mpgc(1) and one page per subcommand (mpgc-run(1), mpgc-promp-learn(1), …), made from
# the --help texts by help2man (cmake/MpgMan.cmake finds the subcommands in `mpgc --help`).
find_program(HELP2MAN help2man)
find_program(GZIP gzip REQUIRED)
if(HELP2MAN AND TARGET mpgc)
  set(MPG_MAN_DIR ${PROJECT_BINARY_DIR}/man)
  add_custom_command(
    OUTPUT ${MPG_MAN_DIR}/mpgc.1.gz
    # Under MPG_SANITIZE, a leak report at exit must not fail the build (the tests check leaks).
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
            ${CMAKE_COMMAND} -DMPGC=$<TARGET_FILE:mpgc> -DHELP2MAN=${HELP2MAN} -DGZIP=${GZIP}
            -DOUT=${MPG_MAN_DIR} -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/MpgMan.cmake
    DEPENDS mpgc ${PROJECT_SOURCE_DIR}/cmake/MpgMan.cmake
    COMMENT "Man pages from mpgc --help")
  add_custom_target(mpg_man ALL DEPENDS ${MPG_MAN_DIR}/mpgc.1.gz)
  install(DIRECTORY ${MPG_MAN_DIR}/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT bin
          FILES_MATCHING PATTERN "*.1.gz")
endif()

include(cmake/MpgDeb.cmake)
