set(CMAKE_AUTOMOC ON)  # QtTest classes are declared in the .cpp (#include "<name>.moc")
exo_add_test(model_test SOURCES model_test.cpp LIBS exo::sim LABELS sim)
exo_add_test(balance_test SOURCES balance_test.cpp LIBS exo::sim LABELS sim)
exo_add_test(interaction_force_test SOURCES interaction_force_test.cpp LIBS exo::sim LABELS sim)
exo_add_test(protocol_test SOURCES protocol_test.cpp LIBS exo::sim LABELS sim)
# < 10 s here; the limit leaves room for a loaded machine
exo_add_test(b_information_test SOURCES b_information_test.cpp LIBS exo::sim LABELS sim TIMEOUT 60)
exo_add_test(environment_test SOURCES environment_test.cpp LIBS exo::sim LABELS sim)
# replaces the global operator new and malloc: one test per executable, as everywhere
exo_add_test(tick_allocation_test SOURCES tick_allocation_test.cpp LIBS exo::sim exo::control LABELS sim)
exo_add_test(reference_dynamics_test SOURCES reference_dynamics_test.cpp LIBS exo::sim LABELS sim)
exo_add_test(wearer_muscles_test SOURCES wearer_muscles_test.cpp LIBS exo::sim LABELS sim)
