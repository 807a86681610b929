# exo::ui_records — between core values and database records, without Qt: the protocol's event
# rows (what the protocol editor edits, `protocol import` stores and the repository keeps beside
# the JSON). Shared by the GUI and the CLI so both store the same rows.
exo_add_library(ui_records protocol_rows.cpp)
target_link_libraries(exo_ui_records PUBLIC exo::sim exo::database)
