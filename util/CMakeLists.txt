# SPDX-License-Identifier: Apache-2.0
# util/: what every stage needs and none owns: whole-file reads and the one atomic writer,
# huge-page memory, worker threads (TBB stays inside), the portable mixer.
file(GLOB MPG_UTIL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mpg_add_library(util
  SOURCES ${MPG_UTIL_SOURCES}
  PRIVATE_DEPS fmt::fmt TBB::tbb)
