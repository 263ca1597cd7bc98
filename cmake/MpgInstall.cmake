# SPDX-License-Identifier: Apache-2.0
# Installation (cmake --install, CPack DEB): the mpg:: libraries with their headers and a CMake
# package (find_package(mpg)), mpgc with man pages from its --help (help2man), the Python
# module (python/CMakeLists.txt). The version is project(mpg VERSION …), defined once.
include(CMakePackageConfigHelpers)

install(DIRECTORY util ir frontend grammar runtime report stdlib
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mpg COMPONENT dev
        FILES_MATCHING PATTERN "*.hpp")
set(MPG_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mpg)
install(EXPORT mpgTargets NAMESPACE mpg:: DESTINATION ${MPG_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/mpgConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/mpgConfig.cmake INSTALL_DESTINATION ${MPG_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mpgConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mpgConfig.cmake ${PROJECT_BINARY_DIR}/mpgConfigVersion.cmake
        DESTINATION ${MPG_CMAKE_DIR} COMPONENT dev)
install(FILES LICENSE README.md CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT bin)

# Man pages: mpgc(1) and one page per subcommand (mpgc-run(1), mpgc-promp-learn(1), …), made from
# the --help texts by help2man (cmake/MpgMan.cmake finds the subcommands in `mpgc --help`).
find_program(HELP2MAN help2man)
if(HELP2MAN AND TARGET mpgc)
  set(MPG_MAN_DIR ${PROJECT_BINARY_DIR}/man)
  add_custom_command(
    OUTPUT ${MPG_MAN_DIR}/mpgc.1
    # Under MPG_SANITIZE, a leak report at exit must not fail the build (the tests check leaks).
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
            ${CMAKE_COMMAND} -DMPGC=$<TARGET_FILE:mpgc> -DHELP2MAN=${HELP2MAN}
            -DOUT=${MPG_MAN_DIR} -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/MpgMan.cmake
    DEPENDS mpgc ${PROJECT_SOURCE_DIR}/cmake/MpgMan.cmake
    COMMENT "Man pages from mpgc --help")
  add_custom_target(mpg_man ALL DEPENDS ${MPG_MAN_DIR}/mpgc.1)
  install(DIRECTORY ${MPG_MAN_DIR}/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT bin
          FILES_MATCHING PATTERN "*.1")
endif()

# `cpack -G DEB` in the build folder: mpg_<version>_amd64.deb, installing under /usr.
set(CPACK_PACKAGE_NAME mpg)
set(CPACK_PACKAGE_VENDOR "mpg developers")
set(CPACK_PACKAGE_CONTACT "mpg developers <mpg@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Compiler and runtime for attributed probabilistic grammars of movement primitives")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE amd64)
# mpgc and the module link libfmt9, libtbb12 and libstdc++ (ldd); mpgc opens libcairo2 and libgvc6
# with dlopen at its first figure (report/shared_library.hpp), so they stay dependencies; the module
# needs the python3 it was built for and NumPy (MPG_DEB_PYTHON_DEPENDS, set by python/ when the
# module is built); the CMake package (headers, static libraries) needs the -dev packages
# find_package looks for.
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libc6, libstdc++6, libgcc-s1, libfmt9, libtbb12, libcairo2, libgvc6, libeigen3-dev, libfmt-dev, libtbb-dev, nlohmann-json3-dev, tao-pegtl-dev")
if(MPG_DEB_PYTHON_DEPENDS)
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", ${MPG_DEB_PYTHON_DEPENDS}")
endif()
include(CPack)
