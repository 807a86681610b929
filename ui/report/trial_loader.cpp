#include "ui/report/trial_loader.h"

#include <stdexcept>
#include <string>

#include "database/patient_repository.h"
#include "database/protocol_repository.h"
#include "database/sample_repository.h"
#include "database/session_repository.h"

namespace exo::report {

std::vector<TrialInput> loadTrials(const Database& db, const std::vector<int64_t>& ids) {
  SessionRepository sessions(db);
  SampleRepository samples(db);
  PatientRepository patients(db);
  ProtocolRepository protocols(db);
  std::vector<TrialInput> trials;
  for (int64_t id : ids) {
    const auto s = sessions.Find(id);
    if (!s) {
      throw std::invalid_argument("no session with id " + std::to_string(id) + " in " +
                                  db.path());
    }
    TrialInput t;
    t.session_id = id;
    t.controller = s->params.controller;
    t.status = std::string(SessionStatusName(s->status));
    t.body_weight_support_pct = s->params.body_weight_support_pct;
    t.seed = s->params.seed;
    if (s->patient_id) {
      if (auto p = patients.Find(*s->patient_id)) t.patient = p->code;
    }
    if (s->protocol_id) {
      if (auto p = protocols.Find(*s->protocol_id)) t.protocol = p->name;
    }
    t.samples = samples.ReadSamples(id);
    if (t.samples.empty()) {
      throw std::invalid_argument("session " + std::to_string(id) + " (" + t.status +
                                  ") has no samples to report");
    }
    t.fell = s->status == SessionStatus::kFell;
    for (const SessionEvent& e : samples.ReadEvents(id)) t.fell |= e.type == EventType::kFall;
    trials.push_back(std::move(t));
  }
  return trials;
}

}  // namespace exo::report
