exo_add_bench(optimal_gait_bench optimal_gait_bench.cpp exo::control exo::learn)
