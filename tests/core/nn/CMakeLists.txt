exo_add_test(mlp_test SOURCES mlp_test.cpp LIBS exo::nn)
exo_add_test(gaussian_policy_test SOURCES gaussian_policy_test.cpp LIBS exo::nn)
exo_add_test(running_normalizer_test SOURCES running_normalizer_test.cpp LIBS exo::nn)
exo_add_test(model_file_test SOURCES model_file_test.cpp LIBS exo::nn)
