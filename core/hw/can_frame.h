#pragma once
// Qt-free CAN frame and the two interfaces every piece of bus logic is written against: a sink
// that sends frames and a participant that reacts to frames and to time. The protocol code
// (master, drive and sensor simulators) only sees these, so it runs unchanged on a QCanBusDevice
// (core/hw/can_bus.h), on an in-memory link in tests, or on a real SocketCAN interface.

#include <array>
#include <chrono>
#include <cstdint>
#include <initializer_list>

namespace exo::hw {

/// Monotonic clock of all bus timing (heartbeats, SDO timeouts, SYNC deadlines).
using BusClock = std::chrono::steady_clock;
using BusTime = BusClock::time_point;

/// One classic CAN 2.0A frame (11-bit identifier, up to 8 data bytes). Trivially copyable.
struct CanFrame {
  uint32_t id = 0;   ///< 11-bit identifier (the CANopen COB-ID)
  uint8_t len = 0;   ///< data length code, 0..8
  bool rtr = false;  ///< remote transmission request
  std::array<uint8_t, 8> data{};

  /// Frame with identifier `id` and the given payload bytes (at most 8 are used).
  static CanFrame Make(uint32_t id, std::initializer_list<uint8_t> bytes) {
    CanFrame f;
    f.id = id;
    for (uint8_t b : bytes) {
      if (f.len == 8) {
        break;
      }
      f.data[f.len++] = b;
    }
    return f;
  }
  friend bool operator==(const CanFrame&, const CanFrame&) = default;
};

/// Where bus logic puts the frames it sends. Implementations must not allocate on the hot path.
class CanFrameSink {
 public:
  virtual ~CanFrameSink() = default;
  /// Queues `frame` for transmission; false if the frame could not be queued (counted by the
  /// implementation). Called only from the thread that runs the participants.
  virtual bool Send(const CanFrame& frame) noexcept = 0;
};

/// Conditions of the bus as a whole, reported by the transport (not by a node).
enum class BusFault : uint8_t {
  kBusOff,        ///< the local controller went bus-off (error frame)
  kErrorPassive,  ///< controller error counters high (error passive / warning)
  kDisconnected,  ///< the device or the virtual bus connection went away
  kWriteFailed,   ///< a frame could not be written
  kOther          ///< any other device error
};

/// A piece of bus logic: the CANopen master, one simulated drive, one sensor node. All methods
/// are called from one thread (the bus I/O thread), never concurrently.
class CanParticipant {
 public:
  virtual ~CanParticipant() = default;
  /// The bus is connected; first call. Slaves send their boot-up message here.
  virtual void OnStart(BusTime now, CanFrameSink& out) = 0;
  /// A frame from another node arrived.
  virtual void OnFrame(const CanFrame& frame, BusTime now, CanFrameSink& out) = 0;
  /// Called periodically (about every millisecond): timers, heartbeats, SYNC, dynamics.
  virtual void Poll(BusTime now, CanFrameSink& out) = 0;
  /// The transport reports a bus condition. Default: ignored.
  virtual void OnBusFault(BusFault /*fault*/, BusTime /*now*/) {}
};

/// Little-endian field access, as CANopen puts every multi-byte value on the wire.
inline uint16_t GetU16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
inline uint32_t GetU32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}
inline void PutU16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
inline void PutU32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) {
    p[i] = static_cast<uint8_t>(v >> (8 * i));
  }
}

}  // namespace exo::hw
