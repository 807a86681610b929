#include "database/migrations.h"

#include <array>

namespace exo {

namespace {

// Enumerations are checked in SQL; numeric ranges are checked in C++ (validation.cpp) only, so
// they live in one place. Recorded data (samples, events) has no CHECKs: the recorder must store
// what happened, a NaN reads back as NaN (stored as NULL).

// v1: the clinic's reference data and the audit log.
constexpr std::string_view kV1 = R"sql(
CREATE TABLE patients (
  id INTEGER PRIMARY KEY,
  code TEXT NOT NULL UNIQUE COLLATE NOCASE,
  name TEXT NOT NULL,
  birth_year INTEGER NOT NULL,
  sex TEXT NOT NULL CHECK (sex IN ('unspecified', 'female', 'male', 'other')),
  height_m REAL NOT NULL,
  weight_kg REAL NOT NULL,
  thigh_length_m REAL,
  shank_length_m REAL,
  diagnosis TEXT NOT NULL DEFAULT '',
  affected_side TEXT NOT NULL CHECK (affected_side IN ('none', 'left', 'right', 'both')),
  notes TEXT NOT NULL DEFAULT '',
  created_at TEXT NOT NULL,
  updated_at TEXT NOT NULL
) STRICT;

CREATE TABLE protocols (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE COLLATE NOCASE,
  description TEXT NOT NULL DEFAULT '',
  json TEXT NOT NULL,
  event_count INTEGER NOT NULL,
  created_at TEXT NOT NULL,
  updated_at TEXT NOT NULL
) STRICT;

CREATE TABLE perturbation_events (
  id INTEGER PRIMARY KEY,
  protocol_id INTEGER NOT NULL REFERENCES protocols(id) ON DELETE CASCADE,
  ordinal INTEGER NOT NULL,
  kind TEXT NOT NULL CHECK (kind IN ('push', 'interaction')),
  trigger_kind TEXT NOT NULL CHECK (trigger_kind IN ('time', 'phase', 'joint_angle')),
  trigger_value REAL NOT NULL,
  trigger_value_max REAL,
  trigger_cycle INTEGER NOT NULL DEFAULT 0,
  trigger_rising INTEGER NOT NULL DEFAULT 1,
  trigger_joint TEXT NOT NULL DEFAULT '',
  segment TEXT NOT NULL,  -- one segment name, or alternatives separated by '|'
  magnitude_n REAL NOT NULL,
  magnitude_max_n REAL,
  direction_x REAL NOT NULL,
  direction_y REAL NOT NULL,
  direction_z REAL NOT NULL,
  duration_s REAL NOT NULL,  -- negative: until released
  UNIQUE (protocol_id, ordinal)
) STRICT;

CREATE TABLE audit_log (
  id INTEGER PRIMARY KEY,
  at_utc TEXT NOT NULL,
  who TEXT NOT NULL,
  table_name TEXT NOT NULL,
  row_id INTEGER NOT NULL,
  action TEXT NOT NULL CHECK (action IN ('insert', 'update', 'delete')),
  change TEXT NOT NULL
) STRICT;
CREATE INDEX audit_log_row ON audit_log (table_name, row_id);

CREATE TRIGGER audit_log_no_update BEFORE UPDATE ON audit_log
BEGIN
  SELECT RAISE(ABORT, 'audit_log is append-only: UPDATE refused');
END;
CREATE TRIGGER audit_log_no_delete BEFORE DELETE ON audit_log
BEGIN
  SELECT RAISE(ABORT, 'audit_log is append-only: DELETE refused');
END;
)sql";

// v2: sessions and what they record.
constexpr std::string_view kV2 = R"sql(
CREATE TABLE sessions (
  id INTEGER PRIMARY KEY,
  patient_id INTEGER REFERENCES patients(id) ON DELETE RESTRICT,
  protocol_id INTEGER REFERENCES protocols(id) ON DELETE RESTRICT,
  status TEXT NOT NULL
    CHECK (status IN ('planned', 'running', 'completed', 'aborted', 'interrupted')),
  planned_at TEXT NOT NULL,
  started_at TEXT,
  ended_at TEXT,
  run_by TEXT NOT NULL DEFAULT '',
  notes TEXT NOT NULL DEFAULT '',
  dropped_samples INTEGER NOT NULL DEFAULT 0,
  dropped_events INTEGER NOT NULL DEFAULT 0
) STRICT;
CREATE INDEX sessions_patient ON sessions (patient_id);
CREATE INDEX sessions_protocol ON sessions (protocol_id);
CREATE INDEX sessions_status ON sessions (status);

CREATE TABLE session_params (
  session_id INTEGER PRIMARY KEY REFERENCES sessions(id) ON DELETE CASCADE,
  controller TEXT NOT NULL,
  mode TEXT NOT NULL CHECK (mode IN ('simulation', 'hardware')),
  duration_s REAL,
  gait_cycles INTEGER,
  walking_speed_mps REAL NOT NULL,
  body_weight_support_pct REAL NOT NULL,
  friction REAL NOT NULL,
  f_max_hip_n REAL NOT NULL,
  f_max_knee_n REAL NOT NULL,
  f_min_n REAL NOT NULL,
  safety_threshold_n REAL NOT NULL,
  seed INTEGER NOT NULL,
  CHECK ((duration_s IS NULL) <> (gait_cycles IS NULL))
) STRICT;

-- one row per control tick; tick numbers every sample the control loop produced, so a gap
-- shows where the recorder's queue overflowed. Joint columns are ExoJoint order.
-- force_leg: -1 none, 0 right thigh, 1 left thigh, 2 right shank, 3 left shank (ForceLeg).
CREATE TABLE samples (
  id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  tick INTEGER NOT NULL,
  time_s REAL,
  phase REAL,
  q_right_hip REAL, q_left_hip REAL, q_right_knee REAL, q_left_knee REAL,
  q_ref_right_hip REAL, q_ref_left_hip REAL, q_ref_right_knee REAL, q_ref_left_knee REAL,
  command_right_hip REAL, command_left_hip REAL, command_right_knee REAL, command_left_knee REAL,
  zmp_x REAL, zmp_y REAL,
  cop_x REAL, cop_y REAL,
  support_centre_x REAL, support_centre_y REAL,
  zmp_support_scale REAL,
  zmp_margin_m REAL,
  xcom_margin_m REAL,
  support_points INTEGER NOT NULL,
  pelvis_x_m REAL,
  pelvis_z_m REAL,
  force_x_n REAL, force_y_n REAL, force_z_n REAL,
  force_n REAL,
  force_leg INTEGER NOT NULL,
  flags INTEGER NOT NULL,
  inside INTEGER GENERATED ALWAYS AS (flags & 1) VIRTUAL,
  abnormal INTEGER GENERATED ALWAYS AS ((flags >> 1) & 1) VIRTUAL,
  corrected INTEGER GENERATED ALWAYS AS ((flags >> 2) & 1) VIRTUAL,
  perturbed INTEGER GENERATED ALWAYS AS ((flags >> 3) & 1) VIRTUAL,
  fallen INTEGER GENERATED ALWAYS AS ((flags >> 4) & 1) VIRTUAL,
  safety_hold INTEGER GENERATED ALWAYS AS ((flags >> 5) & 1) VIRTUAL,
  UNIQUE (session_id, tick)
) STRICT;
CREATE INDEX samples_session_time ON samples (session_id, time_s);

-- type is EventTypeName() of core/session/session_event.h
CREATE TABLE events (
  id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  time_s REAL,
  type TEXT NOT NULL,
  code INTEGER NOT NULL,
  value REAL,
  message TEXT NOT NULL
) STRICT;
CREATE INDEX events_session_time ON events (session_id, time_s);

CREATE TABLE metrics (
  id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  name TEXT NOT NULL,
  value REAL,
  unit TEXT NOT NULL,
  UNIQUE (session_id, name)
) STRICT;
)sql";

// v3: 'fell' is a status of its own (issue 20 §2). SQLite cannot change a CHECK in place, so the
// sessions table is rebuilt (SQLite's "other kinds of table schema changes"; Database::Migrate
// turns foreign keys off while migrating and checks them before the commit). Rows that ended with
// a fall event, stored as 'completed' (CLI) or 'aborted' (GUI) before, become 'fell', each with
// an audit row saying so.
constexpr std::string_view kV3 = R"sql(
INSERT INTO audit_log (at_utc, who, table_name, row_id, action, change)
SELECT strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), 'schema migration 3', 'sessions', s.id, 'update',
       'status ' || s.status || ' -> fell: the session ended with a fall'
FROM sessions s
WHERE s.status IN ('completed', 'aborted')
  AND EXISTS (SELECT 1 FROM events e WHERE e.session_id = s.id AND e.type = 'fall')
ORDER BY s.id;

CREATE TABLE sessions_v3 (
  id INTEGER PRIMARY KEY,
  patient_id INTEGER REFERENCES patients(id) ON DELETE RESTRICT,
  protocol_id INTEGER REFERENCES protocols(id) ON DELETE RESTRICT,
  status TEXT NOT NULL
    CHECK (status IN ('planned', 'running', 'completed', 'fell', 'aborted', 'interrupted')),
  planned_at TEXT NOT NULL,
  started_at TEXT,
  ended_at TEXT,
  run_by TEXT NOT NULL DEFAULT '',
  notes TEXT NOT NULL DEFAULT '',
  dropped_samples INTEGER NOT NULL DEFAULT 0,
  dropped_events INTEGER NOT NULL DEFAULT 0
) STRICT;

INSERT INTO sessions_v3 (id, patient_id, protocol_id, status, planned_at, started_at, ended_at,
                         run_by, notes, dropped_samples, dropped_events)
SELECT s.id, s.patient_id, s.protocol_id,
       CASE WHEN s.status IN ('completed', 'aborted')
                 AND EXISTS (SELECT 1 FROM events e WHERE e.session_id = s.id AND e.type = 'fall')
            THEN 'fell' ELSE s.status END,
       s.planned_at, s.started_at, s.ended_at, s.run_by, s.notes, s.dropped_samples,
       s.dropped_events
FROM sessions s;

DROP TABLE sessions;
ALTER TABLE sessions_v3 RENAME TO sessions;
CREATE INDEX sessions_patient ON sessions (patient_id);
CREATE INDEX sessions_protocol ON sessions (protocol_id);
CREATE INDEX sessions_status ON sessions (status);
)sql";

// v4: Table 11 on foot pressure (issue 25 §1; core/geometry/sole_support.h). Samples gain the
// CoP's support scale (NULL, read as NaN, in sessions recorded before). The support_pct_* metrics
// stored until now were computed on the cart-table ZMP: they keep their numbers under the name
// of that measure, cart_table_support_pct_*, each relabelled session with an audit row; those
// sessions have no foot-pressure support_pct_* (their samples hold no CoP scale to compute it).
constexpr std::string_view kV4 = R"sql(
INSERT INTO audit_log (at_utc, who, table_name, row_id, action, change)
SELECT strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), 'schema migration 4', 'sessions', s.id, 'update',
       'metrics support_pct_* -> cart_table_support_pct_*: computed on the cart-table ZMP, '
       || 'not on foot pressure (Table 11)'
FROM sessions s
WHERE EXISTS (SELECT 1 FROM metrics m WHERE m.session_id = s.id AND m.name GLOB 'support_pct_*')
ORDER BY s.id;

UPDATE metrics SET name = 'cart_table_' || name WHERE name GLOB 'support_pct_*';

ALTER TABLE samples ADD COLUMN cop_support_scale REAL;
)sql";

// v5: exports are audited (issue 20 §4): the audit log's action may be 'export' (who exported
// which session, pseudonymised or identified, to which file). The CHECK cannot change in place,
// so the table is rebuilt with its rows, index and append-only triggers; its own triggers go
// with the old table before its rows could be deleted.
constexpr std::string_view kV5 = R"sql(
CREATE TABLE audit_log_v5 (
  id INTEGER PRIMARY KEY,
  at_utc TEXT NOT NULL,
  who TEXT NOT NULL,
  table_name TEXT NOT NULL,
  row_id INTEGER NOT NULL,
  action TEXT NOT NULL CHECK (action IN ('insert', 'update', 'delete', 'export')),
  change TEXT NOT NULL
) STRICT;
INSERT INTO audit_log_v5 (id, at_utc, who, table_name, row_id, action, change)
SELECT id, at_utc, who, table_name, row_id, action, change FROM audit_log ORDER BY id;
DROP TRIGGER audit_log_no_update;
DROP TRIGGER audit_log_no_delete;
DROP TABLE audit_log;
ALTER TABLE audit_log_v5 RENAME TO audit_log;
CREATE INDEX audit_log_row ON audit_log (table_name, row_id);
CREATE TRIGGER audit_log_no_update BEFORE UPDATE ON audit_log
BEGIN
  SELECT RAISE(ABORT, 'audit_log is append-only: UPDATE refused');
END;
CREATE TRIGGER audit_log_no_delete BEFORE DELETE ON audit_log
BEGIN
  SELECT RAISE(ABORT, 'audit_log is append-only: DELETE refused');
END;
)sql";

constexpr std::array<Migration, 5> kMigrations = {{
    {1, "patients, protocols, perturbation events, audit log", kV1},
    {2, "sessions, session parameters, samples, events, metrics", kV2},
    {3, "session status 'fell'; sessions that ended with a fall marked so", kV3},
    {4, "samples' CoP support scale; stored support_pct_* labelled as the cart-table ZMP's", kV4},
    {5, "audit log action 'export'", kV5},
}};

}  // namespace

std::span<const Migration> Migrations() { return kMigrations; }

int LatestSchemaVersion() { return kMigrations.back().version; }

}  // namespace exo
