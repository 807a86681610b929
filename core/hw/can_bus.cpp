#include "core/hw/can_bus.h"

#include <QCanBus>
#include <QCanBusDevice>
#include <QCanBusFrame>
#include <QCoreApplication>
#include <QThread>
#include <QTimer>
#include <QVariant>
#include <algorithm>
#include <cstring>
#include <future>

#include "core/hw/drive_config.h"

namespace exo::hw {

CanBusOptions CanBusOptions::FromSettings(const BusSettings& settings) {
  CanBusOptions o;
  o.plugin = settings.plugin;
  o.interface = settings.interface;
  return o;
}

class CanBus::Worker final : public QObject, public CanFrameSink {
 public:
  Worker(CanBusOptions options, std::vector<CanParticipant*> participants)
      : options_(std::move(options)), participants_(std::move(participants)) {
    local_.reserve(256);
  }

  // I/O thread. Creates and connects the device; `connected` is fulfilled with "" or an error.
  void Open(std::promise<std::string>* connected) {
    connected_ = connected;
    QString error;
    device_.reset(QCanBus::instance()->createDevice(QString::fromStdString(options_.plugin),
                                                    QString::fromStdString(options_.interface),
                                                    &error));
    if (!device_) {
      Report("cannot create the device: " +
             (error.isEmpty() ? std::string("unknown plugin or interface") : error.toStdString()));
      return;
    }
    if (device_->error() != QCanBusDevice::NoError) {  // e.g. virtualcan "Invalid interface"
      Report("cannot create the device: " + device_->errorString().toStdString());
      return;
    }
    // error frames (bus-off, error passive) from socketcan; ignored by virtualcan
    device_->setConfigurationParameter(
        QCanBusDevice::ErrorFilterKey,
        QVariant::fromValue(QCanBusFrame::FrameErrors(QCanBusFrame::AnyError)));
    connect(device_.get(), &QCanBusDevice::framesReceived, this, &Worker::Receive);
    connect(device_.get(), &QCanBusDevice::errorOccurred, this,
            [this](QCanBusDevice::CanBusError e) { DeviceError(e); });
    connect(device_.get(), &QCanBusDevice::stateChanged, this,
            [this](QCanBusDevice::CanBusDeviceState s) { StateChanged(s); });
    if (!device_->connectDevice()) {
      Report("cannot connect: " + device_->errorString().toStdString());
      return;
    }
    if (device_->state() == QCanBusDevice::ConnectedState) {
      StateChanged(device_->state());
    }
  }

  // I/O thread.
  void Close() {
    connected_ = nullptr;
    timer_.reset();
    running_ = false;
    if (device_) {
      device_->disconnect(this);
      if (device_->state() != QCanBusDevice::UnconnectedState) {
        device_->disconnectDevice();
      }
      device_.reset();
    }
  }

  bool Send(const CanFrame& f) noexcept override {
    if (!device_ || !running_) {
      return false;
    }
    QCanBusFrame qf(f.id, QByteArray(reinterpret_cast<const char*>(f.data.data()), f.len));
    if (f.rtr) {
      qf.setFrameType(QCanBusFrame::RemoteRequestFrame);
    }
    if (!device_->writeFrame(qf)) {
      ++stats_.tx_failed;
      if (!write_failing_) {
        write_failing_ = true;
        Fault(BusFault::kWriteFailed);
      }
    } else {
      ++stats_.tx_frames;
      write_failing_ = false;
    }
    if (participants_.size() > 1) {
      local_.push_back({f, sender_});
    }
    return true;
  }

  CanBusStats Stats() const {
    CanBusStats s;
    s.rx_frames = stats_.rx_frames;
    s.tx_frames = stats_.tx_frames;
    s.tx_failed = stats_.tx_failed;
    s.error_frames = stats_.error_frames;
    s.local_deliveries = stats_.local_deliveries;
    s.max_poll_gap_us = stats_.max_poll_gap_us;
    return s;
  }

 private:
  struct Local {
    CanFrame frame;
    std::size_t sender;
  };
  struct AtomicStats {
    std::atomic<uint64_t> rx_frames{0}, tx_frames{0}, tx_failed{0}, error_frames{0},
        local_deliveries{0}, max_poll_gap_us{0};
  };

  void Report(const std::string& error) {
    if (connected_ != nullptr) {
      connected_->set_value(error);
      connected_ = nullptr;
    }
  }

  void StateChanged(QCanBusDevice::CanBusDeviceState s) {
    if (s == QCanBusDevice::ConnectedState && !running_) {
      running_ = true;
      const BusTime now = BusClock::now();
      last_poll_ = now;
      for (std::size_t i = 0; i < participants_.size(); ++i) {
        sender_ = i;
        participants_[i]->OnStart(now, *this);
      }
      DeliverLocal(now);
      timer_ = std::make_unique<QTimer>();
      timer_->setTimerType(Qt::PreciseTimer);
      const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(options_.poll_period);
      timer_->setInterval(static_cast<int>(std::max<int64_t>(1, ms.count())));
      connect(timer_.get(), &QTimer::timeout, this, &Worker::Poll);
      timer_->start();
      Report("");
    } else if (s == QCanBusDevice::UnconnectedState && running_) {
      Fault(BusFault::kDisconnected);
    }
  }

  void DeviceError(QCanBusDevice::CanBusError e) {
    if (!running_) {
      Report(device_->errorString().toStdString());
      return;
    }
    Fault(e == QCanBusDevice::ConnectionError ? BusFault::kDisconnected
          : e == QCanBusDevice::WriteError    ? BusFault::kWriteFailed
                                              : BusFault::kOther);
  }

  void Fault(BusFault fault) {
    const BusTime now = BusClock::now();
    for (CanParticipant* p : participants_) {
      p->OnBusFault(fault, now);
    }
  }

  void Receive() {
    if (!running_) {
      return;
    }
    const BusTime now = BusClock::now();
    while (device_->framesAvailable() > 0) {
      const QCanBusFrame qf = device_->readFrame();
      if (qf.frameType() == QCanBusFrame::ErrorFrame) {
        ++stats_.error_frames;
        const QCanBusFrame::FrameErrors err = qf.error();
        Fault(err & QCanBusFrame::BusOffError       ? BusFault::kBusOff
              : err & QCanBusFrame::ControllerError ? BusFault::kErrorPassive
                                                    : BusFault::kOther);
        continue;
      }
      if (!qf.isValid() || qf.hasExtendedFrameFormat() || qf.hasLocalEcho() ||
          qf.frameId() > 0x7FF) {
        continue;  // CANopen here is 11-bit only
      }
      CanFrame f;
      f.id = qf.frameId();
      f.rtr = qf.frameType() == QCanBusFrame::RemoteRequestFrame;
      const QByteArray payload = qf.payload();
      f.len = static_cast<uint8_t>(std::min<qsizetype>(payload.size(), 8));
      std::memcpy(f.data.data(), payload.constData(), f.len);
      ++stats_.rx_frames;
      for (std::size_t i = 0; i < participants_.size(); ++i) {
        sender_ = i;
        participants_[i]->OnFrame(f, now, *this);
      }
      DeliverLocal(now);
    }
  }

  void Poll() {
    const BusTime now = BusClock::now();
    const auto gap = std::chrono::duration_cast<std::chrono::microseconds>(now - last_poll_);
    last_poll_ = now;
    if (static_cast<uint64_t>(gap.count()) > stats_.max_poll_gap_us) {
      stats_.max_poll_gap_us = static_cast<uint64_t>(gap.count());
    }
    for (std::size_t i = 0; i < participants_.size(); ++i) {
      sender_ = i;
      participants_[i]->Poll(now, *this);
    }
    DeliverLocal(now);
  }

  // frames sent by one participant reach the others of this bus (the device does not echo)
  void DeliverLocal(BusTime now) {
    for (std::size_t k = 0; k < local_.size(); ++k) {
      const Local item = local_[k];
      for (std::size_t i = 0; i < participants_.size(); ++i) {
        if (i == item.sender) {
          continue;
        }
        sender_ = i;
        participants_[i]->OnFrame(item.frame, now, *this);
        ++stats_.local_deliveries;
      }
    }
    local_.clear();
  }

  CanBusOptions options_;
  std::vector<CanParticipant*> participants_;
  std::unique_ptr<QCanBusDevice> device_;
  std::unique_ptr<QTimer> timer_;
  std::promise<std::string>* connected_ = nullptr;
  bool running_ = false;
  bool write_failing_ = false;
  std::size_t sender_ = 0;
  std::vector<Local> local_;
  BusTime last_poll_{};
  AtomicStats stats_;
};

CanBus::CanBus(CanBusOptions options, std::vector<CanParticipant*> participants)
    : description_(options.plugin + ":" + options.interface) {
  if (QCoreApplication::instance() == nullptr) {
    throw CanBusError(description_ + ": a QCoreApplication must exist before a CanBus");
  }
  if (!QCanBus::instance()->plugins().contains(QString::fromStdString(options.plugin))) {
    throw CanBusError(description_ + ": no QCanBus plugin \"" + options.plugin +
                      "\" (have: " + QCanBus::instance()->plugins().join(", ").toStdString() + ")");
  }
  const auto timeout = options.connect_timeout;
  thread_ = std::make_unique<QThread>();
  thread_->setObjectName("can-io " + QString::fromStdString(description_));
  worker_ = new Worker(std::move(options), std::move(participants));
  worker_->moveToThread(thread_.get());
  thread_->start();
  std::promise<std::string> connected;
  std::future<std::string> result = connected.get_future();
  QMetaObject::invokeMethod(
      worker_, [this, &connected] { worker_->Open(&connected); }, Qt::BlockingQueuedConnection);
  std::string error = "did not connect within " + std::to_string(timeout.count()) + " ms";
  if (result.wait_for(timeout) == std::future_status::ready) {
    error = result.get();
  }
  if (!error.empty()) {
    // Report() must not touch `connected` after we leave
    QMetaObject::invokeMethod(
        worker_, [this] { worker_->Close(); }, Qt::BlockingQueuedConnection);
    thread_->quit();
    thread_->wait();
    delete worker_;
    throw CanBusError(description_ + ": " + error);
  }
}

CanBus::~CanBus() {
  QMetaObject::invokeMethod(
      worker_, [this] { worker_->Close(); }, Qt::BlockingQueuedConnection);
  thread_->quit();
  thread_->wait();
  delete worker_;  // its thread has finished
}

CanBusStats CanBus::Stats() const { return worker_->Stats(); }

}  // namespace exo::hw
