#include "core/hw/sdo_server.h"

#include "core/hw/cob_id.h"
#include "core/hw/sdo_abort.h"
#include "core/hw/sdo_codec.h"

namespace exo::hw {

SdoServer::SdoServer(uint8_t node, ObjectDictionary& od, std::chrono::milliseconds timeout)
    : node_(node), od_(od), timeout_(timeout) {}

CanFrame SdoServer::AbortReply(uint32_t code) {
  phase_ = Phase::kIdle;
  return sdo::Abort(SdoTxCobId(node_), index_, sub_, code);
}

std::optional<CanFrame> SdoServer::OnRequest(const CanFrame& frame, BusTime now) {
  if (frame.id != SdoRxCobId(node_)) {
    return std::nullopt;
  }
  const std::optional<sdo::SdoMessage> m = sdo::DecodeRequest(frame);
  if (!m) {
    // an SDO frame we cannot parse (wrong length, block transfer): abort with the mux it names
    if (frame.len >= 4) {
      index_ = GetU16(&frame.data[1]);
      sub_ = frame.data[3];
    }
    return AbortReply(sdo::kAbortCommand);
  }
  deadline_ = now + timeout_;
  switch (static_cast<sdo::ClientCommand>(m->command)) {
    case sdo::ClientCommand::kAbort:
      phase_ = Phase::kIdle;  // the client gave up; no response
      return std::nullopt;

    case sdo::ClientCommand::kInitiateUpload: {
      index_ = m->index;
      sub_ = m->subindex;
      if (const uint32_t abort = od_.ReadBytes(index_, sub_, buffer_); abort != 0) {
        return AbortReply(abort);
      }
      if (sdo::IsExpedited(buffer_.size())) {
        phase_ = Phase::kIdle;
        return sdo::InitiateUploadResponse(node_, index_, sub_, buffer_.data(), buffer_.size());
      }
      phase_ = Phase::kUpload;
      toggle_ = false;
      offset_ = 0;
      return sdo::InitiateUploadResponse(node_, index_, sub_, nullptr, buffer_.size());
    }

    case sdo::ClientCommand::kUploadSegment: {
      if (phase_ != Phase::kUpload) {
        return AbortReply(sdo::kAbortCommand);
      }
      if (m->toggle != toggle_) {
        return AbortReply(sdo::kAbortToggleBit);
      }
      const std::size_t remaining = buffer_.size() - offset_;
      const std::size_t n = remaining < sdo::kSegmentMax ? remaining : sdo::kSegmentMax;
      const bool last = offset_ + n == buffer_.size();
      CanFrame f = sdo::UploadSegmentResponse(node_, toggle_, buffer_.data() + offset_, n, last);
      offset_ += n;
      toggle_ = !toggle_;
      if (last) {
        phase_ = Phase::kIdle;
      }
      return f;
    }

    case sdo::ClientCommand::kInitiateDownload: {
      index_ = m->index;
      sub_ = m->subindex;
      const OdEntry* e = od_.Find(index_, sub_);
      if (e == nullptr) {
        return AbortReply(od_.HasIndex(index_) ? sdo::kAbortNoSubindex : sdo::kAbortNoObject);
      }
      if (m->expedited) {
        // without a size indication the length is that of the object itself
        std::size_t n = m->data_len;
        if (!m->size_indicated && OdTypeSize(e->type) != 0) {
          n = OdTypeSize(e->type);
        }
        if (const uint32_t abort = od_.WriteBytes(index_, sub_, m->data.data(), n); abort != 0) {
          return AbortReply(abort);
        }
        phase_ = Phase::kIdle;
        return sdo::InitiateDownloadResponse(node_, index_, sub_);
      }
      if (e->access == OdAccess::kReadOnly || e->access == OdAccess::kConst) {
        return AbortReply(sdo::kAbortReadOnly);
      }
      size_known_ = m->size_indicated;
      expected_ = m->size;
      if (size_known_ && expected_ > 1024) {
        return AbortReply(sdo::kAbortOutOfMemory);
      }
      buffer_.clear();
      toggle_ = false;
      phase_ = Phase::kDownload;
      return sdo::InitiateDownloadResponse(node_, index_, sub_);
    }

    case sdo::ClientCommand::kDownloadSegment: {
      if (phase_ != Phase::kDownload) {
        return AbortReply(sdo::kAbortCommand);
      }
      if (m->toggle != toggle_) {
        return AbortReply(sdo::kAbortToggleBit);
      }
      buffer_.insert(buffer_.end(), m->data.begin(), m->data.begin() + m->data_len);
      if (buffer_.size() > 1024 || (size_known_ && buffer_.size() > expected_)) {
        return AbortReply(sdo::kAbortLengthTooHigh);
      }
      const bool toggle = toggle_;
      toggle_ = !toggle_;
      if (m->last) {
        if (size_known_ && buffer_.size() != expected_) {
          return AbortReply(sdo::kAbortLengthTooLow);
        }
        if (const uint32_t abort = od_.WriteBytes(index_, sub_, buffer_.data(), buffer_.size());
            abort != 0) {
          return AbortReply(abort);
        }
        phase_ = Phase::kIdle;
      }
      return sdo::DownloadSegmentResponse(node_, toggle);
    }
  }
  return AbortReply(sdo::kAbortCommand);
}

std::optional<CanFrame> SdoServer::CheckTimeout(BusTime now) {
  if (phase_ == Phase::kIdle || now < deadline_) {
    return std::nullopt;
  }
  return AbortReply(sdo::kAbortTimeout);
}

}  // namespace exo::hw
