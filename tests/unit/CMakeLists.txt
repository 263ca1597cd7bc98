# SPDX-License-Identifier: Apache-2.0
# Unit tests, one folder and one binary per area; each folder registers itself.
foreach(area util ir frontend promp grammar induce runtime ide report)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
