# Tests of exo::database: each file its own executable, each against real SQLite files in a
# temporary directory.
set(CMAKE_AUTOMOC ON)  # QtTest classes are declared in the .cpp (#include "<name>.moc")
foreach(name database_open patient_repository audit_log protocol_repository session_repository
        sqlite_recorder session_status_migration)
  exo_add_test(${name}_test SOURCES ${name}_test.cpp LIBS exo::database LABELS database
    TIMEOUT 60)
endforeach()

# kill -9 test: a helper process records until the test SIGKILLs it
add_executable(database_record_helper record_helper.cpp)
target_link_libraries(database_record_helper PRIVATE exo::database)
set_target_properties(database_record_helper PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
exo_add_test(recorder_crash_test SOURCES recorder_crash_test.cpp LIBS exo::database
  LABELS database TIMEOUT 60)
target_compile_definitions(recorder_crash_test PRIVATE
  EXO_DB_RECORD_HELPER="$<TARGET_FILE:database_record_helper>")
add_dependencies(recorder_crash_test database_record_helper)
exo_add_test(dataset_sink_test SOURCES dataset_sink_test.cpp LIBS exo::process_database LABELS database
  TIMEOUT 60)
exo_add_test(support_measure_migration_test SOURCES support_measure_migration_test.cpp
  LIBS exo::database LABELS database TIMEOUT 60)
exo_add_test(session_import_test SOURCES session_import_test.cpp LIBS exo::database LABELS database
  TIMEOUT 60)
