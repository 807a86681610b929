add_executable(exobalance-cli main.cpp cli_args.cpp json_output.cpp simulate_command.cpp
  evaluate_command.cpp train_command.cpp)
target_link_libraries(exobalance-cli PRIVATE exo_app_wiring nlohmann_json::nlohmann_json)
