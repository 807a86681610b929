set(CMAKE_AUTOMOC ON)  # QtTest classes are declared in the .cpp (#include "<name>.moc")
# SessionRunner against a real SimBackend on the shipped MJCF
exo_add_test(session_runner_test SOURCES session_runner_test.cpp LIBS exo::session exo::sim
  LABELS session TIMEOUT 120)
