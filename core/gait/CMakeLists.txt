exo_add_library(gait reference_gait.cpp deepmimic_clip.cpp normative_gait.cpp exo_trajectory.cpp)
target_link_libraries(exo_gait PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
