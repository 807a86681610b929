# Tests mirror the source tree: core/metrics/dtw.cpp -> tests/core/metrics/dtw_test.cpp.
# Each folder's tests are listed in tests/<folder>/CMakeLists.txt.
foreach(folder IN LISTS EXO_FOLDERS)
  add_subdirectory(${folder})
endforeach()
# cmake --install and a session from the installed files
add_subdirectory(install)
