add_executable(exobalance-cli main.cpp cli_args.cpp json_output.cpp simulate_command.cpp
  evaluate_command.cpp train_command.cpp plot_training_command.cpp reference_dynamics_command.cpp)
target_link_libraries(exobalance-cli PRIVATE exo_app_wiring nlohmann_json::nlohmann_json)
target_sources(exobalance-cli PRIVATE clinic_support.cpp patient_command.cpp protocol_command.cpp session_backend.cpp session_command.cpp report_command.cpp export_command.cpp)
target_link_libraries(exobalance-cli PRIVATE exo::database exo_ui_report exo_ui_records)
target_sources(exobalance-cli PRIVATE dataset_command.cpp recognizer_command.cpp corrector_command.cpp recognizer_support.cpp)
target_link_libraries(exobalance-cli PRIVATE exo::database)
target_link_libraries(exobalance-cli PRIVATE exo::hw)
