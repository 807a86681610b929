# The commands of the command-line programs, one library (command_table.cpp lists them and their
# options); each program is a main() that calls RunProgram (program.h).
add_library(exo_cli_commands STATIC program.cpp command_table.cpp cli_args.cpp json_output.cpp
  simulate_command.cpp evaluate_command.cpp train_command.cpp plot_training_command.cpp
  reference_dynamics_command.cpp learned_gait_command.cpp)
target_link_libraries(exo_cli_commands PUBLIC exo_app_wiring nlohmann_json::nlohmann_json)
target_sources(exo_cli_commands PRIVATE clinic_support.cpp patient_command.cpp protocol_command.cpp
  session_backend.cpp session_command.cpp report_command.cpp session_bundle.cpp export_command.cpp import_command.cpp
  dtw_command.cpp)
target_link_libraries(exo_cli_commands PUBLIC exo::database exo_ui_report exo_ui_records)
target_sources(exo_cli_commands PRIVATE dataset_command.cpp recognizer_command.cpp
  corrector_command.cpp recognizer_support.cpp)
target_link_libraries(exo_cli_commands PUBLIC exo::hw exo::process_database)

add_executable(exobalance-cli main.cpp)
target_link_libraries(exobalance-cli PRIVATE exo_cli_commands)
add_executable(exobalance-lab lab_main.cpp)
target_link_libraries(exobalance-lab PRIVATE exo_cli_commands)
target_link_libraries(exo_cli_commands PUBLIC exo_session_service)
