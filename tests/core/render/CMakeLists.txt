set(CMAKE_AUTOMOC ON)  # QtTest classes are declared in the .cpp (#include "<name>.moc")
exo_add_test(offscreen_renderer_test SOURCES offscreen_renderer_test.cpp LIBS exo::render
  LABELS render TIMEOUT 300)
exo_add_test(png_writer_test SOURCES png_writer_test.cpp LIBS exo::render ZLIB::ZLIB LABELS render)
