# runtime/: the ProMP library (runtime/promp/) and, later, the attribute interpreter bound to it.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/promp/CMakeLists.txt)
  add_subdirectory(promp)
endif()
