exo_add_bench(trpo_update_bench trpo_update_bench.cpp exo::learn)
