exo_add_test(reference_gait_test SOURCES reference_gait_test.cpp LIBS exo::gait)
