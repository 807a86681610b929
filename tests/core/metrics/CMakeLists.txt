set(CMAKE_AUTOMOC ON)  # QtTest classes are declared in the .cpp (#include "<name>.moc")
exo_add_test(dtw_test SOURCES dtw_test.cpp LIBS exo::metrics LABELS metrics)
exo_add_test(force_response_test SOURCES force_response_test.cpp LIBS exo::metrics LABELS metrics)
exo_add_test(metrics_accumulator_test SOURCES metrics_accumulator_test.cpp LIBS exo::metrics
  LABELS metrics)
exo_add_test(metric_values_test SOURCES metric_values_test.cpp LIBS exo::metrics LABELS metrics)
exo_add_test(dtw_reference_test SOURCES dtw_reference_test.cpp LIBS exo::metrics LABELS metrics)
