exo_add_test(gae_test SOURCES gae_test.cpp LIBS exo::learn)
exo_add_test(trpo_update_test SOURCES trpo_update_test.cpp LIBS exo::learn)
exo_add_test(trpo_trainer_test SOURCES trpo_trainer_test.cpp LIBS exo::learn mujoco::mujoco TIMEOUT 120)
exo_add_test(rollout_test SOURCES rollout_test.cpp LIBS exo::learn)
