set(CMAKE_AUTOMOC ON)  # QtTest classes are declared in the .cpp (#include "<name>.moc")
exo_add_test(safety_supervisor_test SOURCES safety_supervisor_test.cpp LIBS exo::control
  LABELS control)
exo_add_test(admittance_controller_test SOURCES admittance_controller_test.cpp
  LIBS exo::session exo::sim exo::control LABELS control TIMEOUT 300)
exo_add_test(optimal_gait_controller_test SOURCES optimal_gait_controller_test.cpp
  LIBS exo::control exo::session)
exo_add_test(touchdown_counter_test SOURCES touchdown_counter_test.cpp LIBS exo::control
  LABELS control)
