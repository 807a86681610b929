set(CMAKE_AUTOMOC ON)  # QtTest classes are declared in the .cpp (#include "<name>.moc")
exo_add_test(sdo_test SOURCES sdo_test.cpp LIBS exo::hw LABELS hw TIMEOUT 30)
exo_add_test(cia402_test SOURCES cia402_test.cpp LIBS exo::hw LABELS hw TIMEOUT 30)
exo_add_test(can_protocol_test SOURCES can_protocol_test.cpp LIBS exo::hw LABELS hw TIMEOUT 30)
exo_add_test(drive_config_test SOURCES drive_config_test.cpp LIBS exo::hw LABELS hw TIMEOUT 30)
exo_add_test(canopen_memory_test SOURCES canopen_memory_test.cpp LIBS exo::hw LABELS hw TIMEOUT 60)
# real frames over Qt's virtualcan plugin; each run takes its own free TCP port
exo_add_test(canopen_virtualcan_test SOURCES canopen_virtualcan_test.cpp LIBS exo::hw
  LABELS "hw;virtualcan" TIMEOUT 60)
# the CAN session backend against the simulators over virtualcan (real frames, own free port)
exo_add_test(can_backend_test SOURCES can_backend_test.cpp LIBS exo::hw exo::session
  LABELS "hw;virtualcan" TIMEOUT 180)
# real-time sessions over the virtual bus: a fault must be detected within milliseconds, and
# beside other tests on two cores the 50 Hz loop itself misses its deadlines; run it alone
set_tests_properties(can_backend_test PROPERTIES RUN_SERIAL TRUE)
