exo_add_library(control observation.cpp position_controller.cpp bdmg_controller.cpp admittance_controller.cpp
  safety_supervisor.cpp balance_flag.cpp)
target_link_libraries(exo_control PUBLIC exo::nn exo::gait exo::geometry exo::metrics Eigen3::Eigen)
target_sources(exo_control PRIVATE recognizer_input.cpp supervised_model.cpp optimal_gait_controller.cpp)
