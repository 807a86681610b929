set(CMAKE_AUTOMOC ON)  # QtTest classes are declared in the .cpp (#include "<name>.moc")
exo_add_test(trial_comparison_test SOURCES trial_comparison_test.cpp LIBS exo_ui_report LABELS ui)
exo_add_test(report_output_test SOURCES report_output_test.cpp LIBS exo_ui_report LABELS ui)
exo_add_test(patient_progress_test SOURCES patient_progress_test.cpp LIBS exo_ui_report LABELS ui)
