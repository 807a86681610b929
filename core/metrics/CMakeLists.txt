# exo::metrics — DTW, support-domain proportions, tracking error, compliance response, and the
# streaming accumulator that turns a session's samples into SessionMetrics (DESIGN.md).
exo_add_library(metrics dtw.cpp force_response.cpp metrics_accumulator.cpp metric_values.cpp)
target_link_libraries(exo_metrics PUBLIC exo::gait Eigen3::Eigen)
