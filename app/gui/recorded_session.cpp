#include "app/gui/recorded_session.h"

namespace exo::gui {

ui::SessionResult RecordedSession::finish() {
  const app::StoredSessionResult s = session_->Finish();
  ui::SessionResult r;
  r.session_id = s.session_id;
  r.outcome = s.outcome;
  r.status = s.status;
  r.seconds = s.seconds;
  r.ticks = s.ticks;
  r.overruns = s.overruns;
  r.sink_overflows = s.sink_overflows;
  r.samples_written = s.samples_written;
  r.dropped_samples = s.dropped_samples;
  r.metrics = s.metrics;
  r.metrics_stored = s.metrics_stored;
  r.error = s.error;
  return r;
}

}  // namespace exo::gui
