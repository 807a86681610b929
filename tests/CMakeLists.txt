# Tests mirror the source tree: core/metrics/dtw.cpp -> tests/core/metrics/dtw_test.cpp.
# Each folder's tests are listed in tests/<folder>/CMakeLists.txt.
foreach(folder IN LISTS EXO_FOLDERS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  endif()
endforeach()
