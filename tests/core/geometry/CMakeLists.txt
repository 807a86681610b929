set(CMAKE_AUTOMOC ON)  # QtTest classes are declared in the .cpp (#include "<name>.moc")
exo_add_test(convex_polygon_test SOURCES convex_polygon_test.cpp LIBS exo::geometry LABELS geometry)
exo_add_test(sole_support_test SOURCES sole_support_test.cpp LIBS exo::geometry LABELS geometry)
