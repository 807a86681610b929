#include "core/hw/sdo_codec.h"

#include <algorithm>

#include "core/hw/cob_id.h"

namespace exo::hw::sdo {
namespace {

CanFrame Blank(uint32_t cob_id, uint8_t cs) {
  CanFrame f;
  f.id = cob_id;
  f.len = 8;  // SDO frames are always 8 bytes
  f.data[0] = cs;
  return f;
}

void PutMux(CanFrame& f, uint16_t index, uint8_t sub) {
  PutU16(&f.data[1], index);
  f.data[3] = sub;
}

uint8_t Cs(uint8_t command) { return static_cast<uint8_t>(command << 5); }

// initiate frames of both directions share the n/e/s layout
CanFrame Initiate(uint32_t cob_id, uint8_t command, uint16_t index, uint8_t sub,
                  const uint8_t* data, std::size_t n) {
  CanFrame f;
  if (IsExpedited(n) && data != nullptr) {
    const auto unused = static_cast<uint8_t>(kExpeditedMax - n);
    f = Blank(cob_id, static_cast<uint8_t>(Cs(command) | (unused << 2) | 0x03));
    std::copy_n(data, n, &f.data[4]);
  } else {
    f = Blank(cob_id, static_cast<uint8_t>(Cs(command) | 0x01));
    PutU32(&f.data[4], static_cast<uint32_t>(n));
  }
  PutMux(f, index, sub);
  return f;
}

CanFrame Segment(uint32_t cob_id, uint8_t command, bool toggle, const uint8_t* data, std::size_t n,
                 bool last) {
  n = std::min(n, kSegmentMax);
  const auto unused = static_cast<uint8_t>(kSegmentMax - n);
  CanFrame f = Blank(cob_id, static_cast<uint8_t>(Cs(command) | (toggle ? 0x10 : 0) |
                                                  (unused << 1) | (last ? 0x01 : 0)));
  if (n > 0) {
    std::copy_n(data, n, &f.data[1]);
  }
  return f;
}

void DecodeInitiate(const CanFrame& f, SdoMessage& m) {
  const uint8_t b = f.data[0];
  m.index = GetU16(&f.data[1]);
  m.subindex = f.data[3];
  m.expedited = (b & 0x02) != 0;
  m.size_indicated = (b & 0x01) != 0;
  if (m.expedited) {
    m.data_len = m.size_indicated ? static_cast<uint8_t>(4 - ((b >> 2) & 0x03)) : 4;
    std::copy_n(&f.data[4], m.data_len, m.data.begin());
    m.size = m.data_len;
  } else if (m.size_indicated) {
    m.size = GetU32(&f.data[4]);
  }
}

void DecodeSegment(const CanFrame& f, SdoMessage& m) {
  const uint8_t b = f.data[0];
  m.toggle = (b & 0x10) != 0;
  m.last = (b & 0x01) != 0;
  m.data_len = static_cast<uint8_t>(7 - ((b >> 1) & 0x07));
  std::copy_n(&f.data[1], m.data_len, m.data.begin());
}

void DecodeAbort(const CanFrame& f, SdoMessage& m) {
  m.index = GetU16(&f.data[1]);
  m.subindex = f.data[3];
  m.abort_code = GetU32(&f.data[4]);
}

}  // namespace

CanFrame InitiateDownload(uint8_t node, uint16_t index, uint8_t sub, const uint8_t* data,
                          std::size_t n) {
  return Initiate(SdoRxCobId(node), 1, index, sub, data, n);
}
CanFrame DownloadSegment(uint8_t node, bool toggle, const uint8_t* data, std::size_t n, bool last) {
  return Segment(SdoRxCobId(node), 0, toggle, data, n, last);
}
CanFrame InitiateUpload(uint8_t node, uint16_t index, uint8_t sub) {
  CanFrame f = Blank(SdoRxCobId(node), Cs(2));
  PutMux(f, index, sub);
  return f;
}
CanFrame UploadSegment(uint8_t node, bool toggle) {
  return Blank(SdoRxCobId(node), static_cast<uint8_t>(Cs(3) | (toggle ? 0x10 : 0)));
}

CanFrame InitiateDownloadResponse(uint8_t node, uint16_t index, uint8_t sub) {
  CanFrame f = Blank(SdoTxCobId(node), Cs(3));
  PutMux(f, index, sub);
  return f;
}
CanFrame DownloadSegmentResponse(uint8_t node, bool toggle) {
  return Blank(SdoTxCobId(node), static_cast<uint8_t>(Cs(1) | (toggle ? 0x10 : 0)));
}
CanFrame InitiateUploadResponse(uint8_t node, uint16_t index, uint8_t sub, const uint8_t* data,
                                std::size_t n) {
  return Initiate(SdoTxCobId(node), 2, index, sub, IsExpedited(n) ? data : nullptr, n);
}
CanFrame UploadSegmentResponse(uint8_t node, bool toggle, const uint8_t* data, std::size_t n,
                               bool last) {
  return Segment(SdoTxCobId(node), 0, toggle, data, n, last);
}

CanFrame Abort(uint32_t cob_id, uint16_t index, uint8_t sub, uint32_t abort_code) {
  CanFrame f = Blank(cob_id, Cs(4));
  PutMux(f, index, sub);
  PutU32(&f.data[4], abort_code);
  return f;
}

std::optional<SdoMessage> DecodeRequest(const CanFrame& f) {
  if (f.len != 8 || f.rtr || DecodeCobId(f.id).function != CobFunction::kSdoRx) {
    return std::nullopt;
  }
  SdoMessage m;
  m.command = static_cast<uint8_t>(f.data[0] >> 5);
  switch (static_cast<ClientCommand>(m.command)) {
    case ClientCommand::kDownloadSegment:
      DecodeSegment(f, m);
      break;
    case ClientCommand::kInitiateDownload:
      DecodeInitiate(f, m);
      break;
    case ClientCommand::kInitiateUpload:
      m.index = GetU16(&f.data[1]);
      m.subindex = f.data[3];
      break;
    case ClientCommand::kUploadSegment:
      m.toggle = (f.data[0] & 0x10) != 0;
      break;
    case ClientCommand::kAbort:
      DecodeAbort(f, m);
      break;
    default:
      return std::nullopt;  // 5 = block upload, 6 = block download: not supported
  }
  return m;
}

std::optional<SdoMessage> DecodeResponse(const CanFrame& f) {
  if (f.len != 8 || f.rtr || DecodeCobId(f.id).function != CobFunction::kSdoTx) {
    return std::nullopt;
  }
  SdoMessage m;
  m.command = static_cast<uint8_t>(f.data[0] >> 5);
  switch (static_cast<ServerCommand>(m.command)) {
    case ServerCommand::kUploadSegment:
      DecodeSegment(f, m);
      break;
    case ServerCommand::kDownloadSegment:
      m.toggle = (f.data[0] & 0x10) != 0;
      break;
    case ServerCommand::kInitiateUpload:
      DecodeInitiate(f, m);
      break;
    case ServerCommand::kInitiateDownload:
      m.index = GetU16(&f.data[1]);
      m.subindex = f.data[3];
      break;
    case ServerCommand::kAbort:
      DecodeAbort(f, m);
      break;
    default:
      return std::nullopt;
  }
  return m;
}

}  // namespace exo::hw::sdo
