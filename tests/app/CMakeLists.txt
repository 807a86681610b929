set(CMAKE_AUTOMOC ON)  # QtTest classes are declared in the .cpp (#include "<name>.moc")
# runs the built programs as a user does; their paths come from the targets
exo_add_test(cli_test SOURCES cli_test.cpp LIBS Qt6::Core LABELS app TIMEOUT 180)
target_compile_definitions(cli_test PRIVATE EXO_CLI="$<TARGET_FILE:exobalance-cli>"
  EXO_LAB="$<TARGET_FILE:exobalance-lab>")
add_dependencies(cli_test exobalance-cli exobalance-lab)
# dataset collect -> recognizer -> corrector commands against a real process database
exo_add_test(recognizer_pipeline_test SOURCES recognizer_pipeline_test.cpp LIBS Qt6::Core LABELS app TIMEOUT 180)
target_compile_definitions(recognizer_pipeline_test PRIVATE EXO_CLI="$<TARGET_FILE:exobalance-lab>")
add_dependencies(recognizer_pipeline_test exobalance-lab)
# the clinical-record commands (patient, protocol, session, report, export) against real files
exo_add_test(session_cli_test SOURCES session_cli_test.cpp LIBS exo::database LABELS app TIMEOUT 300)
target_compile_definitions(session_cli_test PRIVATE EXO_CLI="$<TARGET_FILE:exobalance-cli>")
add_dependencies(session_cli_test exobalance-cli)
# sessions on hardware: exobalance-drive-sim as a separate process, the CLI's --backend can
exo_add_test(can_session_test SOURCES can_session_test.cpp LIBS Qt6::Core LABELS "app;virtualcan"
  TIMEOUT 300)
target_compile_definitions(can_session_test PRIVATE EXO_CLI="$<TARGET_FILE:exobalance-cli>"
  EXO_DRIVE_SIM="$<TARGET_FILE:exobalance-drive-sim>")
add_dependencies(can_session_test exobalance-cli exobalance-drive-sim)
# the shipped BDMG loads against the spec and does what its model card says
exo_add_test(shipped_model_test SOURCES shipped_model_test.cpp LIBS exo_app_wiring LABELS app TIMEOUT 300)
# one session service: the CLI's `session run` and the GUI's launcher store the same record
exo_add_test(session_service_test SOURCES session_service_test.cpp LIBS exo_gui_wiring LABELS app
  TIMEOUT 300)
target_compile_definitions(session_service_test PRIVATE EXO_CLI="$<TARGET_FILE:exobalance-cli>")
add_dependencies(session_service_test exobalance-cli)
set_property(TEST session_service_test APPEND PROPERTY ENVIRONMENT "LP_NUM_THREADS=1")
# the command table is the one source of the options: parsers, help and README agree with it
exo_add_test(command_table_test SOURCES command_table_test.cpp LIBS exo_cli_commands LABELS app)
target_compile_definitions(command_table_test PRIVATE EXO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# the clinic's commands of issue 20: default database, dtw, mot, pseudonymised exports, import
exo_add_test(clinic_cli_test SOURCES clinic_cli_test.cpp LIBS exo::database LABELS app TIMEOUT 300)
target_compile_definitions(clinic_cli_test PRIVATE EXO_CLI="$<TARGET_FILE:exobalance-cli>")
add_dependencies(clinic_cli_test exobalance-cli)
# a real-time session over the virtual bus with a separate drive simulator: run it alone, as
# can_backend_test (tests/core/hw)
set_tests_properties(can_session_test PROPERTIES RUN_SERIAL TRUE)
