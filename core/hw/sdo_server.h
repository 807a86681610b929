#pragma once
// SDO server of a simulated slave (CiA 301 §7.2.4): expedited and segmented upload/download
// against an ObjectDictionary, toggle bit checked, aborts with CiA 301 codes, and a timeout
// that drops a stalled segmented transfer. Pure: frames and time in, frames out.

#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/hw/can_frame.h"
#include "core/hw/object_dictionary.h"

namespace exo::hw {

class SdoServer {
 public:
  /// Serves `od` as node `node`; `od` must outlive the server.
  SdoServer(uint8_t node, ObjectDictionary& od,
            std::chrono::milliseconds timeout = std::chrono::milliseconds(1000));

  /// Handles a client → server frame (COB-ID 0x600 + node); returns the response, if any.
  std::optional<CanFrame> OnRequest(const CanFrame& frame, BusTime now);
  /// Aborts a segmented transfer the client stopped driving; returns the abort frame.
  std::optional<CanFrame> CheckTimeout(BusTime now);

 private:
  enum class Phase { kIdle, kUpload, kDownload };
  CanFrame AbortReply(uint32_t code);

  uint8_t node_;
  ObjectDictionary& od_;
  std::chrono::milliseconds timeout_;
  Phase phase_ = Phase::kIdle;
  uint16_t index_ = 0;
  uint8_t sub_ = 0;
  bool toggle_ = false;
  std::vector<uint8_t> buffer_;
  std::size_t offset_ = 0;
  bool size_known_ = false;
  uint32_t expected_ = 0;
  BusTime deadline_{};
};

}  // namespace exo::hw
