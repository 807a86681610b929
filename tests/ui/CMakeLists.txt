# GUI tests: real widgets on the offscreen platform, driven with QTest key and mouse events,
# against real SQLite files and, for sessions, the GUI's own wiring (app/gui).
set(CMAKE_AUTOMOC ON)
foreach(name patients_screen protocol_editor new_session_flow emergency_stop report_export
    settings_screen session_review_screen background_task demo_data live_session_screen)
  exo_add_test(${name}_test SOURCES ${name}_test.cpp LIBS exo_gui_wiring LABELS ui TIMEOUT 180)
  set_property(TEST ${name}_test APPEND PROPERTY ENVIRONMENT "LP_NUM_THREADS=1")
endforeach()
# the report's own tests (ui/report)
add_subdirectory(report)
