#include "ui/common/session_summary.h"

#include <QCoreApplication>
#include <map>

#include "database/metric_repository.h"
#include "database/patient_repository.h"
#include "database/protocol_repository.h"
#include "database/sample_repository.h"
#include "database/session_repository.h"

namespace exo::ui {
namespace {

SessionEnd classify(const SessionRecord& r, const std::vector<SessionEvent>& events) {
  switch (r.status) {
    case SessionStatus::kPlanned: return SessionEnd::kPlanned;
    case SessionStatus::kRunning: return SessionEnd::kRunning;
    case SessionStatus::kInterrupted: return SessionEnd::kInterrupted;
    case SessionStatus::kCompleted: return SessionEnd::kCompleted;
    case SessionStatus::kFell: return SessionEnd::kFallen;
    case SessionStatus::kAborted: break;
  }
  // the most severe reason recorded wins
  SessionEnd end = SessionEnd::kAborted;
  for (const SessionEvent& e : events) {
    switch (e.type) {
      case EventType::kEmergencyStop: return SessionEnd::kEmergencyStopped;
      case EventType::kFall: end = SessionEnd::kFallen; break;
      case EventType::kFault:
        if (end != SessionEnd::kFallen) end = SessionEnd::kFault;
        break;
      case EventType::kStop:
        if (end == SessionEnd::kAborted) end = SessionEnd::kStopped;
        break;
      default: break;
    }
  }
  return end;
}

SessionSummary summarise(const Database& db, SessionRecord r,
                         std::map<int64_t, QString>& patients, std::map<int64_t, QString>& protocols) {
  SessionSummary s;
  if (r.patient_id) {
    auto it = patients.find(*r.patient_id);
    if (it == patients.end()) {
      auto p = PatientRepository(db).Find(*r.patient_id);
      it = patients.emplace(*r.patient_id, p ? QString::fromStdString(p->code) : QString()).first;
    }
    s.patient_code = it->second;
  }
  if (r.protocol_id) {
    auto it = protocols.find(*r.protocol_id);
    if (it == protocols.end()) {
      auto p = ProtocolRepository(db).Find(*r.protocol_id);
      it = protocols.emplace(*r.protocol_id, p ? QString::fromStdString(p->name) : QString()).first;
    }
    s.protocol_name = it->second;
  }
  s.metrics = MetricRepository(db).Read(r.id);
  s.end = r.status == SessionStatus::kAborted ? classify(r, SampleRepository(db).ReadEvents(r.id))
                                              : classify(r, {});
  s.record = std::move(r);
  return s;
}

}  // namespace

QString sessionEndText(SessionEnd end) {
  const char* text = "";
  switch (end) {
    case SessionEnd::kPlanned: text = QT_TRANSLATE_NOOP("exo::ui::SessionEnd", "planned"); break;
    case SessionEnd::kRunning: text = QT_TRANSLATE_NOOP("exo::ui::SessionEnd", "running"); break;
    case SessionEnd::kCompleted: text = QT_TRANSLATE_NOOP("exo::ui::SessionEnd", "completed"); break;
    case SessionEnd::kStopped: text = QT_TRANSLATE_NOOP("exo::ui::SessionEnd", "stopped"); break;
    case SessionEnd::kEmergencyStopped:
      text = QT_TRANSLATE_NOOP("exo::ui::SessionEnd", "emergency stop");
      break;
    // the database's status name, so every list says a fall the same way (issue 20 §2)
    case SessionEnd::kFallen: text = QT_TRANSLATE_NOOP("exo::ui::SessionEnd", "fell"); break;
    case SessionEnd::kFault: text = QT_TRANSLATE_NOOP("exo::ui::SessionEnd", "fault"); break;
    case SessionEnd::kAborted: text = QT_TRANSLATE_NOOP("exo::ui::SessionEnd", "aborted"); break;
    case SessionEnd::kInterrupted:
      text = QT_TRANSLATE_NOOP("exo::ui::SessionEnd", "interrupted");
      break;
  }
  return QCoreApplication::translate("exo::ui::SessionEnd", text);
}

std::optional<double> SessionSummary::metric(std::string_view name) const {
  for (const MetricValue& m : metrics) {
    if (m.name == name) return m.value;
  }
  return std::nullopt;
}

std::vector<SessionSummary> loadSessionSummaries(const Database& db,
                                                 std::optional<int64_t> patient_id) {
  SessionRepository sessions(db);
  std::vector<SessionRecord> records =
      patient_id ? sessions.ListByPatient(*patient_id) : sessions.ListAll();
  std::map<int64_t, QString> patients, protocols;
  std::vector<SessionSummary> out;
  out.reserve(records.size());
  for (SessionRecord& r : records) out.push_back(summarise(db, std::move(r), patients, protocols));
  return out;
}

SessionSummary loadSessionSummary(const Database& db, int64_t session_id) {
  std::map<int64_t, QString> patients, protocols;
  return summarise(db, SessionRepository(db).Get(session_id), patients, protocols);
}

}  // namespace exo::ui
