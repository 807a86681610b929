# Tests of exo::database: each file its own executable, each against real SQLite files in a
# temporary directory.
set(CMAKE_AUTOMOC ON)  # QtTest classes are declared in the .cpp (#include "<name>.moc")
foreach(name database_open patient_repository audit_log protocol_repository session_repository
        sqlite_recorder)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.cpp)
    exo_add_test(${name}_test SOURCES ${name}_test.cpp LIBS exo::database LABELS database
      TIMEOUT 60)
  endif()
endforeach()
