#pragma once
// SDO client transfer state machine for one server node (CiA 301 §7.2.4): one transfer at a
// time, expedited or segmented in either direction, toggle-bit checked, with a timeout after
// which it sends an abort (0x05040000). Pure: it is fed frames and time, and returns frames.
// Used at configuration time only, never in the control loop (it allocates).

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/hw/can_frame.h"

namespace exo::hw {

/// Outcome of one SDO transfer.
struct SdoResult {
  uint8_t node = 0;
  uint16_t index = 0;
  uint8_t subindex = 0;
  bool write = false;  ///< download (true) or upload (false)
  bool ok = false;
  bool timed_out = false;     ///< no response within the timeout
  uint32_t abort_code = 0;    ///< 0 if ok; the server's, or the one this client sent
  std::vector<uint8_t> data;  ///< uploaded bytes (little-endian for numbers)
  std::string message;        ///< empty if ok, else "node 3 SDO read 0x1008:00: 0x0602... ..."

  /// Uploaded value as an unsigned little-endian integer (up to 8 bytes).
  uint64_t AsUnsigned() const;
  /// Uploaded value sign-extended from its length.
  int64_t AsSigned() const;
  /// Uploaded bytes as text (VISIBLE_STRING), trailing NULs removed.
  std::string AsString() const;
};

/// Little-endian bytes of the low `size` bytes of `value`, for SDO downloads.
std::vector<uint8_t> LittleEndianBytes(uint64_t value, std::size_t size);

/// SDO client for one server. Not thread safe; lives in the bus I/O thread.
class SdoClient {
 public:
  /// `node`: the server's node id (1..127); `timeout`: per response.
  SdoClient(uint8_t node, std::chrono::milliseconds timeout);

  uint8_t node() const { return node_; }
  /// True while a transfer is in progress.
  bool Busy() const { return phase_ != Phase::kIdle && phase_ != Phase::kDone; }

  /// Starts reading index:sub. Precondition: !Busy(). Returns the request frame to send.
  CanFrame StartUpload(uint16_t index, uint8_t sub, BusTime now);
  /// Starts writing `data` to index:sub (expedited if <= 4 bytes, else segmented).
  CanFrame StartDownload(uint16_t index, uint8_t sub, std::vector<uint8_t> data, BusTime now);

  /// Feeds a server → client frame (COB-ID 0x580 + node). Returns the next frame to send, if
  /// any (a segment request, or an abort on a protocol error).
  std::optional<CanFrame> OnResponse(const CanFrame& frame, BusTime now);
  /// Ends a transfer whose response is overdue; returns the abort frame to send.
  std::optional<CanFrame> CheckTimeout(BusTime now);
  /// The result of the last transfer once it has ended (then the client is idle again).
  std::optional<SdoResult> TakeResult();

 private:
  enum class Phase { kIdle, kUploadInit, kUploadSegment, kDownloadInit, kDownloadSegment, kDone };

  void Begin(Phase phase, uint16_t index, uint8_t sub, bool write, BusTime now);
  void Finish(bool ok, uint32_t abort_code, bool timed_out, const std::string& why);
  CanFrame FailAndAbort(uint32_t abort_code, const std::string& why);
  CanFrame NextDownloadSegment();

  uint8_t node_;
  std::chrono::milliseconds timeout_;
  Phase phase_ = Phase::kIdle;
  BusTime deadline_{};
  bool toggle_ = false;
  std::size_t offset_ = 0;      // download: bytes sent so far
  uint32_t expected_size_ = 0;  // upload: size indicated by the server (0 = unknown)
  bool size_known_ = false;
  SdoResult result_;
};

}  // namespace exo::hw
