exo_add_bench(render_bench render_bench.cpp exo::render)
