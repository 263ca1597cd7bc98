# SPDX-License-Identifier: Apache-2.0
# The Debian packages (`cpack` in the build folder; docs/packaging.md), split as Debian splits a
# library with a tool: mpgc (the driver and its man pages; runtime libraries only), libmpg-dev
# (public headers, static libraries, CMake package; the -dev packages they need) and python3-mpg
# (the module). Each has the copyright file and the changelogs of cmake/deb/, gzip -9n
# compressed, and its lintian overrides, each explained there. The Debian revision and the
# maintainer are those of the newest entry of cmake/deb/changelog, whose upstream version must be
# project(mpg VERSION …).

# The newest changelog entry: "mpg (VERSION-REVISION) …" and its " -- NAME <MAIL>  DATE" line.
set(MPG_DEB_DIR ${PROJECT_SOURCE_DIR}/cmake/deb)
file(STRINGS ${MPG_DEB_DIR}/changelog MPG_DEB_HEAD LIMIT_COUNT 1)
file(STRINGS ${MPG_DEB_DIR}/changelog MPG_DEB_TRAILER REGEX "^ -- " LIMIT_COUNT 1)
if(NOT MPG_DEB_HEAD MATCHES "^mpg \\(([0-9.]+)-([0-9]+)\\) ")
  message(FATAL_ERROR "cmake/deb/changelog:1: want 'mpg (VERSION-REVISION) …', got '${MPG_DEB_HEAD}'")
endif()
if(NOT CMAKE_MATCH_1 STREQUAL PROJECT_VERSION)
  message(FATAL_ERROR "cmake/deb/changelog:1: version ${CMAKE_MATCH_1}, project(mpg VERSION "
                      "${PROJECT_VERSION}): add a changelog entry for the new version")
endif()
set(CPACK_DEBIAN_PACKAGE_RELEASE ${CMAKE_MATCH_2})
if(NOT MPG_DEB_TRAILER MATCHES "^ -- (.+ <[^>]+>)  ")
  message(FATAL_ERROR "cmake/deb/changelog: no ' -- NAME <MAIL>  DATE' line")
endif()
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${CMAKE_MATCH_1}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MPG_DEB_DIR}/changelog)

# changelog.Debian.gz (the packaging's) and changelog.gz (upstream's CHANGELOG.md), as dh_compress
# makes them.
set(MPG_DEB_OUT ${PROJECT_BINARY_DIR}/deb)
add_custom_command(
  OUTPUT ${MPG_DEB_OUT}/changelog.Debian.gz ${MPG_DEB_OUT}/changelog.gz
  COMMAND ${CMAKE_COMMAND} -E make_directory ${MPG_DEB_OUT}
  COMMAND ${GZIP} -9nc ${MPG_DEB_DIR}/changelog > ${MPG_DEB_OUT}/changelog.Debian.gz
  COMMAND ${GZIP} -9nc ${PROJECT_SOURCE_DIR}/CHANGELOG.md > ${MPG_DEB_OUT}/changelog.gz
  DEPENDS ${MPG_DEB_DIR}/changelog ${PROJECT_SOURCE_DIR}/CHANGELOG.md
  COMMENT "Debian changelogs")
add_custom_target(mpg_deb_changelogs ALL
                  DEPENDS ${MPG_DEB_OUT}/changelog.Debian.gz ${MPG_DEB_OUT}/changelog.gz)

# Per package (component → name): /usr/share/doc/NAME/{copyright, changelog.Debian.gz,
# changelog.gz} and /usr/share/lintian/overrides/NAME. EXCLUDE_FROM_ALL: only in the packages
# (cpack installs component by component), not in a plain `cmake --install`.
set(MPG_DEB_PACKAGES bin:mpgc dev:libmpg-dev)
if(TARGET mpg_python)
  list(APPEND MPG_DEB_PACKAGES python:python3-mpg)
endif()
set(CPACK_COMPONENTS_ALL "")
foreach(entry IN LISTS MPG_DEB_PACKAGES)
  string(REPLACE ":" ";" entry ${entry})
  list(GET entry 0 component)
  list(GET entry 1 package)
  list(APPEND CPACK_COMPONENTS_ALL ${component})
  string(TOUPPER ${component} upper)
  set(CPACK_DEBIAN_${upper}_PACKAGE_NAME ${package})
  install(FILES ${MPG_DEB_DIR}/copyright ${MPG_DEB_OUT}/changelog.Debian.gz ${MPG_DEB_OUT}/changelog.gz
          DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/${package} COMPONENT ${component}
          EXCLUDE_FROM_ALL)
  if(EXISTS ${MPG_DEB_DIR}/${package}.lintian-overrides)
    install(FILES ${MPG_DEB_DIR}/${package}.lintian-overrides
            DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/lintian/overrides RENAME ${package}
            COMPONENT ${component} EXCLUDE_FROM_ALL)
  endif()
endforeach()

# Linked with full RELRO, as Debian's hardening links (dpkg-buildflags): a link flag only.
foreach(target mpgc mpg_python)
  if(TARGET ${target})
    target_link_options(${target} PRIVATE -Wl,-z,relro -Wl,-z,now)
  endif()
endforeach()

# Stripped as dh_strip strips (CPACK_STRIP_FILES sets CMAKE_INSTALL_DO_STRIP): CMake strips
# mpgc and the module of their symbols; then the compiler's .comment and .note sections go, and
# the static libraries lose debug sections and get deterministic archive headers. Runs after the
# install rules of tools/ and python/ (policy CMP0082).
set(MPG_DEB_STRIP "${CMAKE_STRIP} --remove-section=.comment --remove-section=.note")
set(MPG_DEB_ROOT "\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}")
install(CODE "if(CMAKE_INSTALL_DO_STRIP)
  execute_process(COMMAND ${MPG_DEB_STRIP} ${MPG_DEB_ROOT}/${CMAKE_INSTALL_BINDIR}/mpgc COMMAND_ERROR_IS_FATAL ANY)
endif()" COMPONENT bin)
install(CODE "if(CMAKE_INSTALL_DO_STRIP)
  file(GLOB libraries ${MPG_DEB_ROOT}/${CMAKE_INSTALL_LIBDIR}/libmpg_*.a)
  execute_process(COMMAND ${MPG_DEB_STRIP} --strip-debug --enable-deterministic-archives \${libraries}
                  COMMAND_ERROR_IS_FATAL ANY)
endif()" COMPONENT dev)
if(TARGET mpg_python)
  install(CODE "if(CMAKE_INSTALL_DO_STRIP)
  file(GLOB modules ${MPG_DEB_ROOT}/${MPG_PYTHON_INSTALL_DIR}/mpg/_mpg*.so)
  execute_process(COMMAND ${MPG_DEB_STRIP} --strip-unneeded \${modules} COMMAND_ERROR_IS_FATAL ANY)
endif()" COMPONENT python)
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_PACKAGE_NAME mpg)
set(CPACK_DEBIAN_PACKAGE_SOURCE mpg)
set(CPACK_PACKAGE_VENDOR "mpg developers")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # NAME_VERSION-REVISION_ARCH.deb
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE amd64)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_STRIP_FILES ON)
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ
    GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)

set(CPACK_DEBIAN_BIN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
# Shared-library dependencies from dpkg-shlibdeps (libc6, libstdc++6, libgcc-s1, libfmt9,
# libtbb12 with their versions). mpgc and programs that draw with mpg::report open libcairo2 and
# libgvc6 with dlopen at the first figure (report/shared_library.hpp): added by hand. libmpg-dev
# depends on the -dev packages of what its headers include (Eigen) and of what its static
# libraries link (fmt, TBB, found by the CMake package); PEGTL, nlohmann_json and CLI11 are not
# needed. The module needs the python3 it was built for and NumPy (MPG_DEB_PYTHON_DEPENDS).
set(CPACK_DEBIAN_BIN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PYTHON_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_BIN_PACKAGE_DEPENDS "libcairo2, libgvc6")
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libeigen3-dev, libfmt-dev, libtbb-dev, libcairo2, libgvc6")
set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS "${MPG_DEB_PYTHON_DEPENDS}")

# Descriptions: a synopsis, then lines of at most 78 characters ("." is an empty line).
set(MPG_DEB_ABOUT "mpg compiles and runs attributed probabilistic context-free grammars that
sequence robot movement primitives, after Lioutikov et al., Learning attribute
grammars for movement primitive sequencing (IJRR 2020). A grammar says which
primitives may follow which; its attributes adapt each primitive to the task
and keep the trajectory continuous.")
set(CPACK_DEBIAN_BIN_DESCRIPTION "compiler and runtime for grammars of movement primitives
${MPG_DEB_ABOUT}
.
This package holds mpgc, the command line driver, and its man pages. It checks
and formats grammars, parses demonstrations, samples and fits grammars, learns
libraries of probabilistic movement primitives from demonstrated segments,
induces grammars by MCMC, runs a grammar for targets to a continuous
trajectory, writes figures and HTML reports, and serves editors as a language
server.")
set(CPACK_DEBIAN_DEV_DESCRIPTION "movement primitive grammars - development files
${MPG_DEB_ABOUT}
.
This package holds the C++20 static libraries (mpg::frontend, mpg::grammar,
mpg::runtime, mpg::report and what they link), their public headers under
/usr/include/mpg and the CMake package: find_package(mpg).")
set(CPACK_DEBIAN_PYTHON_DESCRIPTION "movement primitive grammars - Python 3 module
${MPG_DEB_ABOUT}
.
This package holds the Python 3 module mpg: compile, parse, sample, fit,
induce and run grammars, and learn primitive libraries, with NumPy arrays.")
include(CPack)
