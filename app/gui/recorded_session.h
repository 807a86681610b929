#pragma once
// A session the GUI runs: the LiveSession the screens see, over the one session service
// (app/wiring/session_service.h), which plans, records, runs and stores it as the CLI does.

#include <memory>

#include "app/wiring/session_service.h"
#include "ui/session/live_session.h"

namespace exo::gui {

/// The service's session translated for the UI; every call goes to it.
class RecordedSession final : public ui::LiveSession {
 public:
  explicit RecordedSession(std::unique_ptr<app::ServiceSession> session)
      : session_(std::move(session)) {}

  int64_t sessionId() const override { return session_->SessionId(); }
  double controlPeriod() const override { return session_->ControlPeriod(); }
  double plannedDuration() const override { return session_->PlannedDuration(); }
  double gaitCycleDuration() const override { return session_->GaitCycleDuration(); }
  SessionSnapshot snapshot() const override { return session_->Snapshot(); }
  std::size_t recentSamples(Sample* out, std::size_t max) const override {
    return session_->RecentSamples(out, max);
  }
  ConvexPolygon supportPolygon() const override { return session_->SupportPolygon(); }
  void post(SessionCommand command) override { session_->Post(command); }
  const mjModel* model() const override { return session_->ViewModel(); }
  void copyQpos(double* out) const override { session_->CopyQpos(out); }
  bool realtimeScheduling() const override { return session_->RealtimeScheduling(); }
  bool loopEnded() const override { return session_->LoopEnded(); }
  ui::SessionResult finish() override;

 private:
  std::unique_ptr<app::ServiceSession> session_;
};

}  // namespace exo::gui
