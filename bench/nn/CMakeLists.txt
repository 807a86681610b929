exo_add_bench(policy_forward_bench policy_forward_bench.cpp exo::nn)
