# exo::learn — TRPO (rollouts, GAE, trust-region step, value fit, checkpoints).
exo_add_library(learn
  gae.cpp
  rollout.cpp
  trpo_checkpoint.cpp
  trpo_config.cpp
  trpo_trainer.cpp
  trpo_update.cpp)
find_package(Threads REQUIRED)
target_link_libraries(exo_learn PUBLIC exo::nn Eigen3::Eigen Threads::Threads)
