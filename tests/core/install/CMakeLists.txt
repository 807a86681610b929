set(CMAKE_AUTOMOC ON)  # QtTest classes are declared in the .cpp (#include "<name>.moc")
exo_add_test(data_dirs_test SOURCES data_dirs_test.cpp LIBS exo::install Qt6::Core LABELS install)
