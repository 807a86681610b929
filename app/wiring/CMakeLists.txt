# The wiring shared by the executables: builds controllers by name, runs simulated sessions.
add_library(exo_app_wiring STATIC controllers.cpp simulated_session.cpp frame_writer.cpp
  training_plot.cpp)
target_link_libraries(exo_app_wiring PUBLIC exo::session exo::sim exo::control exo::render exo::metrics
  exo::learn exo::install Qt6::Gui)

# The one session service of the CLI and the GUI (plan, record, run, store, finish): needs the
# database and the CAN drives, so it is a library of its own above exo_app_wiring.
add_library(exo_session_service STATIC session_service.cpp)
target_link_libraries(exo_session_service PUBLIC exo_app_wiring exo::database exo::hw)
