// Helper process of recorder_crash_test: records session <id> of <database> at 200 Hz until it
// is killed. Each sample's time_s is the wall-clock time (s since the Unix epoch), so the test
// can compare the last stored sample with the moment it sent SIGKILL.
//
//   database_record_helper <database> <session id>
// Prints "recording" on stdout once the session is running.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <thread>

#include "database/sqlite_recorder.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s <database> <session id>\n", argv[0]);
    return 2;
  }
  try {
    exo::SqliteRecorder recorder(argv[1], std::atoll(argv[2]), "record_helper");
    std::printf("recording\n");
    std::fflush(stdout);
    auto next = std::chrono::steady_clock::now();
    for (int tick = 0;; ++tick) {
      exo::Sample s;
      s.time_s = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
                     .count();
      s.phase = (tick % 100) / 100.0;
      s.force_n = tick;
      recorder.PushSample(s);
      if (tick % 200 == 0) {
        recorder.PushEvent(exo::SessionEvent::Make(s.time_s, exo::EventType::kInfo, "second"));
      }
      next += std::chrono::milliseconds(5);
      std::this_thread::sleep_until(next);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "record_helper: %s\n", e.what());
    return 1;
  }
}
