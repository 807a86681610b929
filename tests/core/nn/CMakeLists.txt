exo_add_test(mlp_test SOURCES mlp_test.cpp LIBS exo::nn)
