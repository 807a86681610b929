# exo::database — the clinical record in one SQLite file (docs/architecture.md).
# Depends on core's value types (core/metrics, core/session, core/gait) and sqlite3; no Qt.
find_package(Threads REQUIRED)

exo_add_library(database
  audit_log.cpp
  database.cpp
  metric_repository.cpp
  migrations.cpp
  patient_repository.cpp
  protocol_repository.cpp
  records.cpp
  sample_repository.cpp
  session_recovery.cpp
  session_repository.cpp
  session_run_lock.cpp
  sqlite_recorder.cpp
  statement.cpp
  validation.cpp)
target_link_libraries(exo_database PUBLIC exo::metrics exo::session SQLite::SQLite3 Eigen3::Eigen
  Threads::Threads)

# exo::process_database — the process database of the recognizer and corrector (paper §3-§4),
# a file of its own; the research side: it stores core/learn's training samples
exo_add_library(process_database process_database.cpp)
target_link_libraries(exo_process_database PUBLIC exo::database exo::learn)
# where the clinic database lives when no file is named (XDG data directory)
target_sources(exo_database PRIVATE database_location.cpp)
# a finished session copied in whole (exobalance-cli import)
target_sources(exo_database PRIVATE session_import.cpp)
