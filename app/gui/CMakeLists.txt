# The clinician's GUI. exo_gui_wiring holds what builds the parts (the session launcher over
# MuJoCo or the CAN drives + SQLite, the first-start data, the scripted runs) so that the GUI
# tests use the same wiring as the executable.
set(CMAKE_AUTOMOC ON)
add_library(exo_gui_wiring STATIC session_launcher.cpp recorded_session.cpp demo_data.cpp
  gui_automation.cpp)
target_link_libraries(exo_gui_wiring PUBLIC exo::ui exo_session_service)

add_executable(exobalance main.cpp)
target_link_libraries(exobalance PRIVATE exo_gui_wiring)
