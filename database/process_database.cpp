#include "database/process_database.h"

#include <sqlite3.h>

#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <stdexcept>
#include <string>

namespace exo {
namespace {

// v1: collection runs, transitions (M_B, M_S, X, Y, labels), PSO corrections.
// Columns mirror core/learn/process_sample.h; joint columns are model order
// (core/gait/joints.h), exo columns ExoJoint order, segment columns ForceLeg order.
// source: 0 evaluation, 1-4 training stage; sets: 1 balance set, 2 compliance set (bits);
// force_leg: -1 none, 0 right thigh, 1 left thigh, 2 right shank, 3 left shank.
constexpr std::string_view kProcessV1 = R"sql(
CREATE TABLE dataset_runs (
  id INTEGER PRIMARY KEY,
  source INTEGER NOT NULL CHECK (source BETWEEN 0 AND 4),
  policy_path TEXT NOT NULL,
  policy_crc32 INTEGER NOT NULL,
  stochastic INTEGER NOT NULL CHECK (stochastic IN (0, 1)),
  balance_period INTEGER NOT NULL,
  compliance_period INTEGER NOT NULL,
  seed INTEGER NOT NULL,
  code_version TEXT NOT NULL,
  note TEXT NOT NULL DEFAULT '',
  created_at TEXT NOT NULL
) STRICT;

CREATE TABLE transitions (
  id INTEGER PRIMARY KEY,
  run_id INTEGER NOT NULL REFERENCES dataset_runs(id) ON DELETE CASCADE,
  episode INTEGER NOT NULL,
  step INTEGER NOT NULL,
  sets INTEGER NOT NULL,
  time_s REAL,
  phase REAL,
  zmp_x REAL, zmp_y REAL,
  support_centre_x REAL, support_centre_y REAL,
  hull_points INTEGER NOT NULL,
  q_chest_x REAL, q_chest_y REAL, q_chest_z REAL, q_neck_x REAL,
  q_neck_y REAL, q_neck_z REAL, q_right_shoulder_x REAL, q_right_shoulder_y REAL,
  q_right_shoulder_z REAL, q_right_elbow_y REAL, q_right_wrist_y REAL, q_left_shoulder_x REAL,
  q_left_shoulder_y REAL, q_left_shoulder_z REAL, q_left_elbow_y REAL, q_left_wrist_y REAL,
  q_right_hip_x REAL, q_right_hip_y REAL, q_right_hip_z REAL, q_right_knee_y REAL,
  q_right_ankle_x REAL, q_right_ankle_y REAL, q_right_ankle_z REAL, q_left_hip_x REAL,
  q_left_hip_y REAL, q_left_hip_z REAL, q_left_knee_y REAL, q_left_ankle_x REAL,
  q_left_ankle_y REAL, q_left_ankle_z REAL,
  force_x_n REAL, force_y_n REAL, force_z_n REAL,
  force_leg INTEGER NOT NULL,
  force_f_max_n REAL,
  right_thigh_x REAL, right_thigh_z REAL, left_thigh_x REAL, left_thigh_z REAL,
  right_shank_x REAL, right_shank_z REAL, left_shank_x REAL, left_shank_z REAL,
  command_right_hip REAL, command_left_hip REAL, command_right_knee REAL, command_left_knee REAL,
  nearest_right_hip REAL, nearest_left_hip REAL, nearest_right_knee REAL, nearest_left_knee REAL,
  inside INTEGER NOT NULL,
  balanced_next INTEGER NOT NULL,
  force_next_n REAL,
  force_leg_next INTEGER NOT NULL,
  fallen_next INTEGER NOT NULL,
  UNIQUE (run_id, episode, step)
) STRICT;
CREATE INDEX transitions_sets ON transitions (sets);

CREATE TABLE corrections (
  transition_id INTEGER PRIMARY KEY REFERENCES transitions(id) ON DELETE CASCADE,
  z_right_hip REAL, z_left_hip REAL, z_right_knee REAL, z_left_knee REAL,
  objective REAL, r_b REAL, r_s REAL,
  original_objective REAL,
  iterations INTEGER NOT NULL,
  evaluations INTEGER NOT NULL,
  terminated INTEGER NOT NULL,
  seed INTEGER NOT NULL,
  recognizer TEXT NOT NULL
) STRICT;
)sql";

// recognizer feature spec v2 (core/control/recognizer_input.h): the XCoM, NULL in older rows;
// `inside` holds b_t, an input since v2 (b is one-step capturability, core/control/balance_flag.h)
constexpr std::string_view kProcessV2 = R"sql(
ALTER TABLE transitions ADD COLUMN xcom_x REAL;
ALTER TABLE transitions ADD COLUMN xcom_y REAL;
ALTER TABLE transitions ADD COLUMN xcom_margin REAL;
)sql";

// recognizer feature spec v3: the exo joints' velocities (ExoJoint order), NULL in older rows
constexpr std::string_view kProcessV3 = R"sql(
ALTER TABLE transitions ADD COLUMN qd_right_hip REAL;
ALTER TABLE transitions ADD COLUMN qd_left_hip REAL;
ALTER TABLE transitions ADD COLUMN qd_right_knee REAL;
ALTER TABLE transitions ADD COLUMN qd_left_knee REAL;
)sql";

constexpr std::array<Migration, 3> kProcessMigrations = {{
    {1, "dataset runs, transitions, PSO corrections", kProcessV1},
    {2, "XCoM of recognizer feature spec v2", kProcessV2},
    {3, "exo joint velocities of recognizer feature spec v3", kProcessV3},
}};

// transition columns after id, in the order Bind/Read use them
std::string TransitionColumns() {
  std::string c =
      "run_id, episode, step, sets, time_s, phase, zmp_x, zmp_y, support_centre_x, "
      "support_centre_y, xcom_x, xcom_y, xcom_margin, hull_points";
  for (std::string_view n : kJointNames) c += ", q_" + std::string(n);
  c += ", force_x_n, force_y_n, force_z_n, force_leg, force_f_max_n, right_thigh_x, right_thigh_z, "
       "left_thigh_x, left_thigh_z, right_shank_x, right_shank_z, left_shank_x, left_shank_z, "
       "command_right_hip, command_left_hip, command_right_knee, command_left_knee, "
       "nearest_right_hip, nearest_left_hip, nearest_right_knee, nearest_left_knee, inside, "
       "balanced_next, force_next_n, force_leg_next, fallen_next, qd_right_hip, qd_left_hip, "
       "qd_right_knee, qd_left_knee";
  return c;
}
constexpr int kTransitionColumnCount = 14 + 30 + 5 + 8 + 8 + 5 + 4;

std::string UtcNow() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

int64_t QueryInt64(const ProcessDatabase& db, std::string_view sql) {
  Statement s = db.Prepare(sql);
  return s.Step() ? s.Int64(0) : 0;
}

// BEGIN IMMEDIATE ... COMMIT, rolled back unless committed
class WriteTransaction {
 public:
  explicit WriteTransaction(const ProcessDatabase& db, sqlite3* handle) : db_(db), handle_(handle) {
    db_.Exec("BEGIN IMMEDIATE");
  }
  ~WriteTransaction() {
    if (!done_) sqlite3_exec(handle_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void Commit() {
    db_.Exec("COMMIT");
    done_ = true;
  }

 private:
  const ProcessDatabase& db_;
  sqlite3* handle_;
  bool done_ = false;
};

ForceLeg LegFromInt(int64_t v) {
  return (v >= 0 && v <= 3) ? static_cast<ForceLeg>(v) : ForceLeg::kNone;
}

}  // namespace

std::span<const Migration> ProcessMigrations() { return kProcessMigrations; }

ProcessDatabase::ProcessDatabase(const std::string& path) : path_(path) {
  const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
  const int rc = sqlite3_open_v2(path.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string cause = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close_v2(db_);
    db_ = nullptr;
    throw DatabaseError(DatabaseErrorText(path, "open", cause), rc);
  }
  try {
    sqlite3_extended_result_codes(db_, 1);
    sqlite3_busy_timeout(db_, 5000);
    // read-only checks first: a refused file is left as it was
    int64_t application_id = 0;
    try {
      application_id = QueryInt64(*this, "PRAGMA application_id");
    } catch (const DatabaseError& e) {
      if ((e.sqlite_code() & 0xff) == SQLITE_NOTADB) {
        throw DatabaseError("file " + path_ +
                                " is not an ExoBalance process database: it is not an "
                                "SQLite file (" +
                                e.what() + ")",
                            e.sqlite_code());
      }
      throw;
    }
    const int64_t version = QueryInt64(*this, "PRAGMA user_version");
    const int64_t objects = QueryInt64(*this, "SELECT count(*) FROM sqlite_schema");
    if (application_id != kApplicationId && (application_id != 0 || version != 0 || objects != 0)) {
      throw DatabaseError(
          "file " + path_ + " is not an ExoBalance process database (application_id " +
          std::to_string(application_id) + ", user_version " + std::to_string(version) + ", " +
          std::to_string(objects) + " schema objects); it was not changed");
    }
    const int latest = kProcessMigrations.back().version;
    if (version > latest) {
      throw DatabaseError("file " + path_ + " was written by a newer ExoBalance (process schema " +
                          std::to_string(version) + ", this build supports " +
                          std::to_string(latest) + ")");
    }
    if (path != ":memory:") {
      Statement journal = Prepare("PRAGMA journal_mode = WAL");
      const std::string mode = journal.Step() ? journal.Text(0) : "";
      if (mode != "wal") {
        throw DatabaseError(DatabaseErrorText(path_, "PRAGMA journal_mode = WAL",
                                              "journal mode is '" + mode + "', WAL is required"));
      }
    }
    Exec("PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = ON");
    for (const Migration& m : kProcessMigrations) {
      WriteTransaction tx(*this, db_);
      const int64_t current = QueryInt64(*this, "PRAGMA user_version");
      if (current >= m.version) continue;
      try {
        Exec(m.sql);
        if (m.version == 1) Exec("PRAGMA application_id = " + std::to_string(kApplicationId));
        Exec("PRAGMA user_version = " + std::to_string(m.version));
        tx.Commit();
      } catch (const DatabaseError& e) {
        throw DatabaseError("file " + path_ + ": process migration " + std::to_string(m.version) +
                                " (" + std::string(m.description) + ") failed: " + e.what(),
                            e.sqlite_code());
      }
    }
    schema_version_ = static_cast<int>(QueryInt64(*this, "PRAGMA user_version"));
  } catch (...) {
    sqlite3_close_v2(db_);
    db_ = nullptr;
    throw;
  }
}

ProcessDatabase::~ProcessDatabase() { sqlite3_close_v2(db_); }

Statement ProcessDatabase::Prepare(std::string_view sql) const {
  return Statement(db_, sql, path_);
}

void ProcessDatabase::Exec(std::string_view sql) const {
  char* message = nullptr;
  const std::string text(sql);
  const int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &message);
  if (rc != SQLITE_OK) {
    const std::string cause = message != nullptr ? message : sqlite3_errstr(rc);
    sqlite3_free(message);
    std::string operation = text.substr(0, text.find('\n'));
    if (operation.size() > 90) operation = operation.substr(0, 90) + " ...";
    throw DatabaseError(DatabaseErrorText(path_, operation, cause), sqlite3_extended_errcode(db_));
  }
}

int64_t ProcessDatabase::InsertRun(const DatasetRunInfo& r) {
  Statement s = Prepare(
      "INSERT INTO dataset_runs (source, policy_path, policy_crc32, stochastic, balance_period, "
      "compliance_period, seed, code_version, note, created_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, "
      "?)");
  // seeds are u64; SQLite integers are i64: stored bit for bit
  s.BindAll(static_cast<int>(r.source), r.policy_path, static_cast<int64_t>(r.policy_crc32),
            r.stochastic ? 1 : 0, r.balance_period, r.compliance_period,
            static_cast<int64_t>(r.seed), r.code_version, r.note, UtcNow());
  s.Run();
  return sqlite3_last_insert_rowid(db_);
}

void ProcessDatabase::InsertTransitions(int64_t run_id, std::span<const ProcessSample> samples) {
  std::string placeholders = "?";
  for (int i = 1; i < kTransitionColumnCount; ++i) placeholders += ", ?";
  WriteTransaction tx(*this, db_);
  Statement s = Prepare("INSERT INTO transitions (" + TransitionColumns() + ") VALUES (" +
                        placeholders + ")");
  for (const ProcessSample& p : samples) {
    const RecognizerInput& in = p.input;
    int k = 1;
    const auto bind = [&](const auto& v) { s.Bind(k++, v); };
    s.Reset();
    bind(run_id);
    bind(p.episode);
    bind(p.step);
    bind(static_cast<int64_t>(p.sets));
    bind(p.time_s);
    bind(p.phase);
    for (double v : in.zmp) bind(v);
    for (double v : in.support_centre) bind(v);
    for (double v : in.xcom) bind(v);
    bind(in.xcom_margin);
    bind(in.hull_points);
    for (double q : in.q) bind(q);
    for (double f : in.force) bind(f);
    bind(static_cast<int>(in.force_leg));
    bind(in.force_f_max);
    for (double c : in.segment_centre) bind(c);
    for (double x : in.command) bind(x);
    for (double y : in.nearest) bind(y);
    bind(in.balanced ? 1 : 0);
    bind(p.balanced_next ? 1 : 0);
    bind(p.force_next_n);
    bind(static_cast<int>(p.force_leg_next));
    bind(p.fallen_next ? 1 : 0);
    for (double qd : in.exo_qd) bind(qd);
    s.Run();
  }
  tx.Commit();
}

std::vector<DatasetRunRecord> ProcessDatabase::Runs() const {
  Statement s = Prepare(
      "SELECT id, source, policy_path, policy_crc32, stochastic, balance_period, "
      "compliance_period, "
      "seed, code_version, note, created_at FROM dataset_runs ORDER BY id");
  std::vector<DatasetRunRecord> runs;
  while (s.Step()) {
    DatasetRunRecord r;
    r.id = s.Int64(0);
    r.info.source = static_cast<ProcessSource>(s.Int64(1));
    r.info.policy_path = s.Text(2);
    r.info.policy_crc32 = static_cast<uint32_t>(s.Int64(3));
    r.info.stochastic = s.Int64(4) != 0;
    r.info.balance_period = static_cast<int>(s.Int64(5));
    r.info.compliance_period = static_cast<int>(s.Int64(6));
    r.info.seed = static_cast<uint64_t>(s.Int64(7));
    r.info.code_version = s.Text(8);
    r.info.note = s.Text(9);
    r.created_at = s.Text(10);
    runs.push_back(std::move(r));
  }
  return runs;
}

std::vector<StoredTransition> ProcessDatabase::LoadTransitions(
    uint32_t sets_mask, std::optional<ProcessSource> source) const {
  std::string sql =
      "SELECT t.id, r.source, " + TransitionColumns() +
      " FROM transitions t JOIN dataset_runs r ON r.id = t.run_id WHERE (t.sets & ?) != 0";
  // column names of the join are unambiguous except id, selected as t.id
  if (source) sql += " AND r.source = ?";
  sql += " ORDER BY t.id";
  Statement s = Prepare(sql);
  s.Bind(1, static_cast<int64_t>(sets_mask));
  if (source) s.Bind(2, static_cast<int>(*source));
  std::vector<StoredTransition> out;
  while (s.Step()) {
    StoredTransition t;
    t.id = s.Int64(0);
    t.source = static_cast<ProcessSource>(s.Int64(1));
    int k = 2;
    ProcessSample& p = t.sample;
    RecognizerInput& in = p.input;
    t.run_id = s.Int64(k++);
    p.episode = s.Int64(k++);
    p.step = static_cast<int32_t>(s.Int64(k++));
    p.sets = static_cast<uint32_t>(s.Int64(k++));
    p.time_s = s.Double(k++);
    p.phase = s.Double(k++);
    in.zmp = {s.Double(k), s.Double(k + 1)};
    in.support_centre = {s.Double(k + 2), s.Double(k + 3)};
    k += 4;
    if (s.IsNull(k + 2)) {
      throw DatabaseError("file " + path_ + ": transition " + std::to_string(t.id) + " of dataset run " +
                          std::to_string(t.run_id) +
                          " has no XCoM: it was collected before recognizer feature spec v2 (and "
                          "with the ZMP-based b); collect the dataset again");
    }
    in.xcom = {s.Double(k), s.Double(k + 1)};
    in.xcom_margin = s.Double(k + 2);
    k += 3;
    in.hull_points = static_cast<int>(s.Int64(k++));
    for (double& q : in.q) q = s.Double(k++);
    for (double& f : in.force) f = s.Double(k++);
    in.force_leg = LegFromInt(s.Int64(k++));
    in.force_f_max = s.Double(k++);
    for (double& c : in.segment_centre) c = s.Double(k++);
    for (double& x : in.command) x = s.Double(k++);
    for (double& y : in.nearest) y = s.Double(k++);
    in.balanced = s.Int64(k++) != 0;
    p.balanced_next = s.Int64(k++) != 0;
    p.force_next_n = s.Double(k++);
    p.force_leg_next = LegFromInt(s.Int64(k++));
    p.fallen_next = s.Int64(k++) != 0;
    // rows collected before spec v3 have no velocities: NaN, which the compliance data set
    // refuses (core/learn/recognizer_training.h); the balance set and the corrector need none
    for (double& qd : in.exo_qd) {
      qd = s.IsNull(k) ? std::numeric_limits<double>::quiet_NaN() : s.Double(k);
      ++k;
    }
    out.push_back(t);
  }
  return out;
}

void ProcessDatabase::StoreCorrections(std::span<const CorrectionRecord> records) {
  WriteTransaction tx(*this, db_);
  Statement s = Prepare(
      "INSERT OR REPLACE INTO corrections (transition_id, z_right_hip, z_left_hip, z_right_knee, "
      "z_left_knee, objective, r_b, r_s, original_objective, iterations, evaluations, terminated, "
      "seed, recognizer) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  for (const CorrectionRecord& c : records) {
    s.Reset();
    s.BindAll(c.transition_id, c.z[0], c.z[1], c.z[2], c.z[3], c.objective, c.r_b, c.r_s,
              c.original_objective, c.iterations, c.evaluations, c.terminated ? 1 : 0,
              static_cast<int64_t>(c.seed), c.recognizer);
    s.Run();
  }
  tx.Commit();
}

std::vector<CorrectionRecord> ProcessDatabase::LoadCorrections() const {
  Statement s = Prepare(
      "SELECT transition_id, z_right_hip, z_left_hip, z_right_knee, z_left_knee, objective, r_b, "
      "r_s, "
      "original_objective, iterations, evaluations, terminated, seed, recognizer FROM corrections "
      "ORDER BY transition_id");
  std::vector<CorrectionRecord> out;
  while (s.Step()) {
    CorrectionRecord c;
    c.transition_id = s.Int64(0);
    for (int e = 0; e < 4; ++e) c.z[static_cast<std::size_t>(e)] = s.Double(1 + e);
    c.objective = s.Double(5);
    c.r_b = s.Double(6);
    c.r_s = s.Double(7);
    c.original_objective = s.Double(8);
    c.iterations = static_cast<int>(s.Int64(9));
    c.evaluations = s.Int64(10);
    c.terminated = s.Int64(11) != 0;
    c.seed = static_cast<uint64_t>(s.Int64(12));
    c.recognizer = s.Text(13);
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<ProcessSourceSummary> ProcessDatabase::Summary() const {
  // OverloadNext (AtOrAboveTolerance of core/control/recognizer_input.h), thighs ?1, shanks ?2
  Statement s = Prepare(R"sql(
    SELECT r.source, count(DISTINCT r.id), count(DISTINCT t.run_id || ':' || t.episode), count(*),
      sum((t.sets & 1) != 0), sum((t.sets & 1) != 0 AND t.balanced_next = 0),
      sum((t.sets & 2) != 0),
      sum((t.sets & 2) != 0 AND ((t.force_leg_next IN (0, 1) AND t.force_next_n >= ?1) OR
                                  (t.force_leg_next IN (2, 3) AND t.force_next_n >= ?2))),
      sum((t.sets & 2) != 0 AND t.force_leg >= 0)
    FROM transitions t JOIN dataset_runs r ON r.id = t.run_id GROUP BY r.source ORDER BY r.source)sql");
  s.Bind(1, ComplianceToleranceN(ForceLeg::kRightThigh) - kForceResolutionN);
  s.Bind(2, ComplianceToleranceN(ForceLeg::kRightShank) - kForceResolutionN);
  std::vector<ProcessSourceSummary> out;
  while (s.Step()) {
    ProcessSourceSummary m;
    m.source = static_cast<ProcessSource>(s.Int64(0));
    m.runs = s.Int64(1);
    m.episodes = s.Int64(2);
    m.samples = s.Int64(3);
    m.balance_samples = s.Int64(4);
    m.imbalance_next = s.Int64(5);
    m.compliance_samples = s.Int64(6);
    m.overload_next = s.Int64(7);
    m.force_active = s.Int64(8);
    out.push_back(m);
  }
  return out;
}

int64_t SqliteDatasetSink::BeginRun(const DatasetRunInfo& info) {
  run_ = db_.InsertRun(info);
  return run_;
}

void SqliteDatasetSink::Write(std::span<const ProcessSample> samples) {
  if (run_ == 0) throw std::logic_error("SqliteDatasetSink::Write before BeginRun");
  db_.InsertTransitions(run_, samples);
  written_ += static_cast<int64_t>(samples.size());
}

}  // namespace exo
