# exo_add_test(<name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>] [TIMEOUT <s>])
# One QtTest executable per test file, registered with CTest; runs offscreen, with EXO_TEST_TMP
# the test tree's scratch folder (made here: a test's QTemporaryDir inside a missing folder is
# invalid, and which test happened to create it first used to decide whether a fresh build passed).
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)
function(exo_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE Qt6::Test ${T_LIBS})
  set_target_properties(${name} PROPERTIES AUTOMOC ON RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  # tests read the source tree's resources and models (an installed program finds its own)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE EXO_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources"
    EXO_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
  add_test(NAME ${name} COMMAND ${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}"
    # XDG_DATA_HOME: the default clinic database of a test is the build's, never the user's
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen;EXO_TEST_TMP=${CMAKE_BINARY_DIR}/test-tmp;XDG_DATA_HOME=${CMAKE_BINARY_DIR}/test-tmp/xdg-data")
endfunction()

# exo_add_library(<name> <sources...>): a core/database/ui target named exo_<name>, alias
# exo::<name>. Its include directory is the source root, passed on to whoever links it.
function(exo_add_library name)
  add_library(exo_${name} STATIC ${ARGN})
  add_library(exo::${name} ALIAS exo_${name})
  target_include_directories(exo_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
endfunction()
