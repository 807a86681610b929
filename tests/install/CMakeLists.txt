# cmake --install into a staging prefix, moved elsewhere, and a session run from the installed
# files (tests/install/install_test.sh). Needs the programs built (the default target).
add_test(NAME install_test
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR}
    ${CMAKE_BINARY_DIR}/test-tmp/install-test)
set_tests_properties(install_test PROPERTIES LABELS install TIMEOUT 120)
