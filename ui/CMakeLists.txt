# exo::ui — the clinician's Qt Widgets screens, their item models, the live view (a render
# thread owning the OSMesa renderer) and the trial report. Depends on core and database only:
# what runs a session is given to it through ui/session/live_session.h by app/gui.
set(CMAKE_AUTOMOC ON)

# report data + PDF rendering (exo_ui_report), and the protocol rows shared with the CLI
add_subdirectory(report)
add_subdirectory(records)

exo_add_library(ui
  main_window.cpp
  common/background_task.cpp
  common/field_message.cpp
  common/session_summary.cpp
  common/user_message.cpp
  patients/patient_form.cpp
  patients/patient_table_model.cpp
  patients/patients_screen.cpp
  patients/progress_view.cpp
  patients/session_history_model.cpp
  protocols/event_form.cpp
  protocols/protocol_editor.cpp
  protocols/protocol_event_model.cpp
  protocols/protocols_screen.cpp
  review/series_chart.cpp
  review/session_review_screen.cpp
  session/frame_view.cpp
  session/live_charts.cpp
  session/live_session_screen.cpp
  session/new_session_screen.cpp
  session/render_thread.cpp
  session/support_view.cpp
  settings/settings_screen.cpp
  settings/ui_settings.cpp
  trial/trial_comparison.cpp
  trial/trial_report_screen.cpp
  trial/trial_runs.cpp)
target_link_libraries(exo_ui PUBLIC exo_ui_records exo_ui_report exo::database exo::render
  exo::session exo::sim exo::metrics Qt6::Widgets Qt6::Charts)
