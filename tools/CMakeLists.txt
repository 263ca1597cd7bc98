# SPDX-License-Identifier: Apache-2.0
# tools/: the mpgc driver. Every subcommand lives in its own cmd_*.cpp and calls the libraries.
if(NOT TARGET mpg::frontend)
  return()
endif()
file(GLOB MPGC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpgc/*.cpp)
add_executable(mpgc ${MPGC_SOURCES})
target_link_libraries(mpgc PRIVATE mpg::frontend mpg::stdlib mpg::ir CLI11::CLI11 fmt::fmt
                                   nlohmann_json::nlohmann_json)
foreach(layer grammar induce promp runtime library_relation report ide lsp)
  if(TARGET mpg::${layer})
    target_link_libraries(mpgc PRIVATE mpg::${layer})
  endif()
endforeach()
mpg_target_options(mpgc)
# The one version, project(mpg VERSION …), reaches `mpgc --version`.
target_compile_definitions(mpgc PRIVATE MPG_VERSION="${PROJECT_VERSION}")
install(TARGETS mpgc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT bin)
