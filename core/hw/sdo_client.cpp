#include "core/hw/sdo_client.h"

#include <cstdio>

#include "core/hw/cob_id.h"
#include "core/hw/sdo_abort.h"
#include "core/hw/sdo_codec.h"

namespace exo::hw {
namespace {

constexpr std::size_t kMaxUpload = 4096;  // larger objects are not used by this project

}  // namespace

uint64_t SdoResult::AsUnsigned() const {
  uint64_t v = 0;
  for (std::size_t i = 0; i < data.size() && i < 8; ++i) {
    v |= static_cast<uint64_t>(data[i]) << (8 * i);
  }
  return v;
}

int64_t SdoResult::AsSigned() const {
  const std::size_t n = data.size() < 8 ? data.size() : 8;
  if (n == 0) {
    return 0;
  }
  const uint64_t v = AsUnsigned();
  const unsigned shift = static_cast<unsigned>(64 - 8 * n);
  return static_cast<int64_t>(v << shift) >> shift;
}

std::string SdoResult::AsString() const {
  std::string s(data.begin(), data.end());
  while (!s.empty() && s.back() == '\0') {
    s.pop_back();
  }
  return s;
}

std::vector<uint8_t> LittleEndianBytes(uint64_t value, std::size_t size) {
  std::vector<uint8_t> out(size);
  for (std::size_t i = 0; i < size; ++i) {
    out[i] = static_cast<uint8_t>(value >> (8 * i));
  }
  return out;
}

SdoClient::SdoClient(uint8_t node, std::chrono::milliseconds timeout)
    : node_(node), timeout_(timeout) {}

void SdoClient::Begin(Phase phase, uint16_t index, uint8_t sub, bool write, BusTime now) {
  phase_ = phase;
  deadline_ = now + timeout_;
  toggle_ = false;
  offset_ = 0;
  expected_size_ = 0;
  size_known_ = false;
  result_ = SdoResult{};
  result_.node = node_;
  result_.index = index;
  result_.subindex = sub;
  result_.write = write;
}

CanFrame SdoClient::StartUpload(uint16_t index, uint8_t sub, BusTime now) {
  Begin(Phase::kUploadInit, index, sub, false, now);
  return sdo::InitiateUpload(node_, index, sub);
}

CanFrame SdoClient::StartDownload(uint16_t index, uint8_t sub, std::vector<uint8_t> data,
                                  BusTime now) {
  Begin(Phase::kDownloadInit, index, sub, true, now);
  result_.data = std::move(data);
  return sdo::InitiateDownload(node_, index, sub, result_.data.data(), result_.data.size());
}

void SdoClient::Finish(bool ok, uint32_t abort_code, bool timed_out, const std::string& why) {
  phase_ = Phase::kDone;
  result_.ok = ok;
  result_.abort_code = abort_code;
  result_.timed_out = timed_out;
  if (!ok) {
    char head[64];
    std::snprintf(head, sizeof head, "node %u SDO %s 0x%04X:%02X: ", unsigned{node_},
                  result_.write ? "write" : "read", unsigned{result_.index},
                  unsigned{result_.subindex});
    result_.message = head + (why.empty() ? sdo::DescribeAbort(abort_code) : why);
  }
}

CanFrame SdoClient::FailAndAbort(uint32_t abort_code, const std::string& why) {
  Finish(false, abort_code, false,
         why.empty() ? "" : why + " (" + sdo::DescribeAbort(abort_code) + ")");
  return sdo::Abort(SdoRxCobId(node_), result_.index, result_.subindex, abort_code);
}

CanFrame SdoClient::NextDownloadSegment() {
  const std::size_t remaining = result_.data.size() - offset_;
  const std::size_t n = remaining < sdo::kSegmentMax ? remaining : sdo::kSegmentMax;
  const bool last = offset_ + n == result_.data.size();
  CanFrame f = sdo::DownloadSegment(node_, toggle_, result_.data.data() + offset_, n, last);
  offset_ += n;
  return f;
}

std::optional<CanFrame> SdoClient::OnResponse(const CanFrame& frame, BusTime now) {
  if (!Busy() || frame.id != SdoTxCobId(node_)) {
    return std::nullopt;
  }
  const std::optional<sdo::SdoMessage> m = sdo::DecodeResponse(frame);
  if (!m) {
    return FailAndAbort(sdo::kAbortCommand, "malformed response");
  }
  const auto cmd = static_cast<sdo::ServerCommand>(m->command);
  if (cmd == sdo::ServerCommand::kAbort) {
    Finish(false, m->abort_code, false, "aborted by server: " + sdo::DescribeAbort(m->abort_code));
    return std::nullopt;
  }
  deadline_ = now + timeout_;
  const bool mux_ok = m->index == result_.index && m->subindex == result_.subindex;
  switch (phase_) {
    case Phase::kUploadInit: {
      if (cmd != sdo::ServerCommand::kInitiateUpload) {
        return FailAndAbort(sdo::kAbortCommand, "unexpected response");
      }
      if (!mux_ok) {
        return FailAndAbort(sdo::kAbortGeneral, "response for another object");
      }
      if (m->expedited) {
        result_.data.assign(m->data.begin(), m->data.begin() + m->data_len);
        Finish(true, 0, false, "");
        return std::nullopt;
      }
      size_known_ = m->size_indicated;
      expected_size_ = m->size;
      if (size_known_ && expected_size_ > kMaxUpload) {
        return FailAndAbort(sdo::kAbortOutOfMemory, "object too large");
      }
      phase_ = Phase::kUploadSegment;
      return sdo::UploadSegment(node_, toggle_);
    }
    case Phase::kUploadSegment: {
      if (cmd != sdo::ServerCommand::kUploadSegment) {
        return FailAndAbort(sdo::kAbortCommand, "unexpected response");
      }
      if (m->toggle != toggle_) {
        return FailAndAbort(sdo::kAbortToggleBit, "");
      }
      result_.data.insert(result_.data.end(), m->data.begin(), m->data.begin() + m->data_len);
      if (result_.data.size() > kMaxUpload ||
          (size_known_ && result_.data.size() > expected_size_)) {
        return FailAndAbort(sdo::kAbortLengthTooHigh, "more data than indicated");
      }
      if (m->last) {
        if (size_known_ && result_.data.size() != expected_size_) {
          return FailAndAbort(sdo::kAbortLengthTooLow, "less data than indicated");
        }
        Finish(true, 0, false, "");
        return std::nullopt;
      }
      toggle_ = !toggle_;
      return sdo::UploadSegment(node_, toggle_);
    }
    case Phase::kDownloadInit: {
      if (cmd != sdo::ServerCommand::kInitiateDownload) {
        return FailAndAbort(sdo::kAbortCommand, "unexpected response");
      }
      if (!mux_ok) {
        return FailAndAbort(sdo::kAbortGeneral, "response for another object");
      }
      if (sdo::IsExpedited(result_.data.size())) {
        Finish(true, 0, false, "");
        return std::nullopt;
      }
      phase_ = Phase::kDownloadSegment;
      return NextDownloadSegment();
    }
    case Phase::kDownloadSegment: {
      if (cmd != sdo::ServerCommand::kDownloadSegment) {
        return FailAndAbort(sdo::kAbortCommand, "unexpected response");
      }
      if (m->toggle != toggle_) {
        return FailAndAbort(sdo::kAbortToggleBit, "");
      }
      if (offset_ == result_.data.size()) {
        Finish(true, 0, false, "");
        return std::nullopt;
      }
      toggle_ = !toggle_;
      return NextDownloadSegment();
    }
    default:
      return std::nullopt;
  }
}

std::optional<CanFrame> SdoClient::CheckTimeout(BusTime now) {
  if (!Busy() || now < deadline_) {
    return std::nullopt;
  }
  char why[64];
  std::snprintf(why, sizeof why, "no response within %lld ms (0x05040000 SDO protocol timed out)",
                static_cast<long long>(timeout_.count()));
  Finish(false, sdo::kAbortTimeout, true, why);
  return sdo::Abort(SdoRxCobId(node_), result_.index, result_.subindex, sdo::kAbortTimeout);
}

std::optional<SdoResult> SdoClient::TakeResult() {
  if (phase_ != Phase::kDone) {
    return std::nullopt;
  }
  phase_ = Phase::kIdle;
  return std::move(result_);
}

}  // namespace exo::hw
