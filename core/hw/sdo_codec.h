#pragma once
// SDO frame encoding and decoding (CiA 301 §7.2.4.3): expedited and segmented upload/download
// with the toggle bit, and abort. Pure functions, no state; the transfer state machines are
// SdoClient (core/hw/sdo_client.h) and SdoServer (core/hw/sdo_server.h).
//
// Byte 0 of every SDO frame is the command specifier: bits 7..5 the command (ccs from client,
// scs from server), then per command: t = toggle (bit 4), n = number of bytes without data,
// e = expedited (bit 1), s = size indicated (bit 0), c = no more segments (bit 0). Bytes 1..2
// are the index (little-endian), byte 3 the sub-index; the data or the size follow.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "core/hw/can_frame.h"

namespace exo::hw::sdo {

/// Client command specifier (ccs), client → server, COB-ID 0x600 + node.
enum class ClientCommand : uint8_t {
  kDownloadSegment = 0,
  kInitiateDownload = 1,
  kInitiateUpload = 2,
  kUploadSegment = 3,
  kAbort = 4
};
/// Server command specifier (scs), server → client, COB-ID 0x580 + node.
enum class ServerCommand : uint8_t {
  kUploadSegment = 0,
  kDownloadSegment = 1,
  kInitiateUpload = 2,
  kInitiateDownload = 3,
  kAbort = 4
};

/// Largest payload of an expedited transfer and of one segment.
inline constexpr std::size_t kExpeditedMax = 4;
inline constexpr std::size_t kSegmentMax = 7;
/// True if `n` bytes go in one expedited frame (1..4; an empty value needs a segmented one).
constexpr bool IsExpedited(std::size_t n) { return n >= 1 && n <= kExpeditedMax; }

/// One decoded SDO frame. Which fields are meaningful depends on `command`:
/// initiate: index, subindex, expedited, size_indicated, size, data (expedited);
/// segment: toggle, last, data; abort: index, subindex, abort_code.
struct SdoMessage {
  uint8_t command = 0;  ///< ClientCommand or ServerCommand value (bits 7..5 of byte 0)
  uint16_t index = 0;
  uint8_t subindex = 0;
  bool expedited = false;
  bool size_indicated = false;
  uint32_t size = 0;  ///< total size of a segmented transfer (if size_indicated)
  bool toggle = false;
  bool last = false;  ///< segment: c bit, no more segments
  uint8_t data_len = 0;
  std::array<uint8_t, 7> data{};
  uint32_t abort_code = 0;
};

// ---- client → server (requests) ----

/// Initiate download of `n` bytes to index:sub: expedited if IsExpedited(n) (data in the frame),
/// otherwise segmented with the size indicated (data follows in DownloadSegment frames).
CanFrame InitiateDownload(uint8_t node, uint16_t index, uint8_t sub, const uint8_t* data,
                          std::size_t n);
/// Download segment: up to 7 bytes, toggle bit, `last` sets the c bit.
CanFrame DownloadSegment(uint8_t node, bool toggle, const uint8_t* data, std::size_t n, bool last);
/// Initiate upload (read) of index:sub.
CanFrame InitiateUpload(uint8_t node, uint16_t index, uint8_t sub);
/// Upload segment request with the toggle bit.
CanFrame UploadSegment(uint8_t node, bool toggle);

// ---- server → client (responses) ----

CanFrame InitiateDownloadResponse(uint8_t node, uint16_t index, uint8_t sub);
CanFrame DownloadSegmentResponse(uint8_t node, bool toggle);
/// Initiate upload response: expedited if IsExpedited(n) (data in the frame), else size-indicated
/// segmented (`data` unused, n is the size).
CanFrame InitiateUploadResponse(uint8_t node, uint16_t index, uint8_t sub, const uint8_t* data,
                                std::size_t n);
CanFrame UploadSegmentResponse(uint8_t node, bool toggle, const uint8_t* data, std::size_t n,
                               bool last);

/// Abort transfer frame on `cob_id` (0x600 + node from a client, 0x580 + node from a server).
CanFrame Abort(uint32_t cob_id, uint16_t index, uint8_t sub, uint32_t abort_code);

/// Decodes a client → server frame; nullopt if it is not a valid SDO request (wrong length,
/// unknown command, reserved bits).
std::optional<SdoMessage> DecodeRequest(const CanFrame& f);
/// Decodes a server → client frame; nullopt if it is not a valid SDO response.
std::optional<SdoMessage> DecodeResponse(const CanFrame& f);

}  // namespace exo::hw::sdo
