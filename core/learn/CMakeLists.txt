# exo::learn — TRPO (rollouts, GAE, trust-region step, value fit, checkpoints).
exo_add_library(learn
  gae.cpp
  rollout.cpp
  trpo_checkpoint.cpp
  trpo_config.cpp
  trpo_trainer.cpp
  trpo_update.cpp
  split_policy.cpp)
find_package(Threads REQUIRED)
target_link_libraries(exo_learn PUBLIC exo::nn Eigen3::Eigen Threads::Threads)
# the abnormal command recognizer and corrector (paper §3-§4): process data, supervised
# training, PSO; rolls out policies in core/sim's environment
target_sources(exo_learn PRIVATE process_collector.cpp pso.cpp supervised_training.cpp
  recognizer_training.cpp command_correction.cpp)
target_link_libraries(exo_learn PUBLIC exo::sim exo::control PRIVATE nlohmann_json::nlohmann_json)
