exo_add_library(sim mujoco_handles.cpp balance.cpp interaction_force.cpp protocol.cpp
  exo_simulation.cpp exo_environment.cpp sim_backend.cpp reference_dynamics.cpp)
target_link_libraries(exo_sim PUBLIC exo::control exo::gait exo::geometry exo::metrics mujoco::mujoco
  Eigen3::Eigen PRIVATE exo::install nlohmann_json::nlohmann_json)
