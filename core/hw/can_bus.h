#pragma once
// The CAN interface: owns one QCanBusDevice, created by plugin and interface name
// (configuration: "socketcan"/"can0" on the clinic machine, "virtualcan"/"can0" or
// "tcp://127.0.0.1:PORT/can0" here), in its own I/O thread that runs a Qt event loop.
//
// Threading (see core/hw/README.md): every CanParticipant attached to a bus is called from
// that bus's I/O thread only — OnStart once connected, OnFrame for each received frame, Poll
// about every poll_period. Frames a participant sends go to the device and, when several
// participants share one bus, to the others too (as on a real bus). No QObject is visible to
// callers: the control loop never touches the bus; it talks to the participant (e.g.
// CanOpenMaster) through that participant's own thread-safe handoff.
//
// virtualcan: the first device opened in a process starts the TCP hub of the plugin in its
// thread; keep that bus alive for as long as any other bus uses the same port.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/hw/can_frame.h"

class QThread;

namespace exo::hw {

struct BusSettings;

/// The device could not be created or connected; what() names plugin and interface.
class CanBusError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CanBusOptions {
  std::string plugin = "virtualcan";
  std::string interface = "can0";
  std::chrono::microseconds poll_period{1000};
  std::chrono::milliseconds connect_timeout{3000};
  /// Plugin and interface of a configuration file's "bus" object.
  static CanBusOptions FromSettings(const BusSettings& settings);
};

/// Counters, readable from any thread.
struct CanBusStats {
  uint64_t rx_frames = 0;
  uint64_t tx_frames = 0;
  uint64_t tx_failed = 0;
  uint64_t error_frames = 0;
  uint64_t local_deliveries = 0;  ///< frames passed between participants of this bus
  uint64_t max_poll_gap_us = 0;   ///< longest interval between two polls
};

class CanBus final {
 public:
  /// Creates and connects the device in a new I/O thread, then starts the participants.
  /// Needs a QCoreApplication. `participants` must outlive the bus. Throws CanBusError if the
  /// plugin does not exist, the device cannot be created, or it does not connect within
  /// options.connect_timeout.
  CanBus(CanBusOptions options, std::vector<CanParticipant*> participants);
  /// Stops calling the participants, closes the device and ends the thread.
  ~CanBus();
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;

  /// Any thread.
  CanBusStats Stats() const;
  /// "virtualcan:can0".
  const std::string& Describe() const { return description_; }

  class Worker;  // the QObject in the I/O thread (can_bus.cpp)

 private:
  std::string description_;
  std::unique_ptr<QThread> thread_;
  Worker* worker_ = nullptr;
};

}  // namespace exo::hw
