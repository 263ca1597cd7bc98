# SPDX-License-Identifier: Apache-2.0
# report/: what the driver hands to people as files (mpg::report): the inducer's trace and every
# figure (plot.hpp, drawn through cairo; graph.hpp, laid out by Graphviz's libgvc). Above the
# libraries; grammar/ and runtime/ never link it. cairo and Graphviz are not linked: their
# headers are used, and the libraries are opened with dlopen at the first figure
# (shared_library.hpp), by the SONAMEs found here.

# The SONAME of the shared library among pkg-config's LIBS whose file is libNAME.so, in OUT.
function(mpg_soname out name)
  set(libs ${ARGN})
  list(FILTER libs INCLUDE REGEX "/lib${name}\\.so$")
  if(NOT libs)
    message(FATAL_ERROR "report/: no lib${name}.so among ${ARGN}")
  endif()
  list(GET libs 0 lib)
  file(REAL_PATH ${lib} real)
  execute_process(COMMAND ${CMAKE_OBJDUMP} -p ${real} OUTPUT_VARIABLE dump RESULT_VARIABLE rc)
  string(REGEX MATCH "SONAME +([^ \n]+)" soname "${dump}")
  if(NOT rc EQUAL 0 OR NOT CMAKE_MATCH_1)
    message(FATAL_ERROR "report/: cannot read the SONAME of ${real} with ${CMAKE_OBJDUMP}")
  endif()
  set(${out} ${CMAKE_MATCH_1} PARENT_SCOPE)
endfunction()
mpg_soname(MPG_CAIRO_SONAME cairo ${CAIRO_LINK_LIBRARIES})
mpg_soname(MPG_CGRAPH_SONAME cgraph ${GVC_LINK_LIBRARIES})
mpg_soname(MPG_GVC_SONAME gvc ${GVC_LINK_LIBRARIES})

file(GLOB MPG_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mpg_add_library(report SOURCES ${MPG_REPORT_SOURCES} DEPS mpg::induce mpg::runtime
  PRIVATE_DEPS mpg::ide ${CMAKE_DL_LIBS} fmt::fmt)
target_include_directories(mpg_report SYSTEM PRIVATE ${CAIRO_INCLUDE_DIRS} ${GVC_INCLUDE_DIRS})
target_compile_options(mpg_report PRIVATE ${CAIRO_CFLAGS_OTHER} ${GVC_CFLAGS_OTHER})
target_compile_definitions(mpg_report PRIVATE MPG_CAIRO_SONAME="${MPG_CAIRO_SONAME}"
  MPG_CGRAPH_SONAME="${MPG_CGRAPH_SONAME}" MPG_GVC_SONAME="${MPG_GVC_SONAME}")
