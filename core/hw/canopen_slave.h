#pragma once
// The CANopen side every simulated node shares (CiA 301): NMT slave with boot-up, heartbeat
// producer (0x1017), heartbeat consumer of the master (0x1016, monitoring from the first
// heartbeat received, on timeout EMCY 0x8130 and NMT pre-operational as 0x1029 = 0 asks),
// SDO server, PDO engine driven by the dictionary's 0x1400/0x1600/0x1800/0x1A00 entries
// (synchronous RPDOs applied at the next SYNC; TPDOs with transmission type 1..240), EMCY
// producer, and the fault switches the simulator needs (mute heartbeat, go silent = bus-off).
// Composed into DriveNode and SensorNode; runs in the bus I/O thread only.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/hw/can_frame.h"
#include "core/hw/nmt.h"
#include "core/hw/object_dictionary.h"
#include "core/hw/pdo_mapping.h"
#include "core/hw/sdo_server.h"

namespace exo::hw {

/// What a received frame did, for the owning node's application logic.
struct SlaveFrameEffect {
  bool sync = false;               ///< SYNC received (operational): update objects, then
                                   ///< call SendSyncTpdos
  bool reset_application = false;  ///< NMT reset node: the dictionary was restored
  bool rpdo_applied = false;       ///< RPDO data were written to the dictionary
};

/// Identity and default PDO maps of a node's communication objects.
struct SlaveIdentity {
  uint8_t node_id = 0;
  uint32_t device_type = 0;  ///< 0x1000
  std::string device_name;   ///< 0x1008 (longer than 4 bytes: read by segmented SDO)
  std::string software_version = "exobalance-sim 1";  ///< 0x100A
  uint32_t vendor_id = 0x00000E60;                    ///< 0x1018:1 (placeholder vendor)
  uint32_t product_code = 0;                          ///< 0x1018:2
  std::vector<PdoMap> default_rpdo;                   ///< RPDO1.. maps, enabled at boot
  std::vector<PdoMap> default_tpdo;  ///< TPDO1.. maps, enabled at boot (transmission type 1)
};

class CanOpenSlave {
 public:
  /// Adds the communication objects (0x1000..0x1A03) to `od`; call before SaveDefaults.
  static void AddCommunicationObjects(ObjectDictionary& od, const SlaveIdentity& id);

  /// `od` (with the communication objects) must outlive the slave.
  CanOpenSlave(uint8_t node_id, ObjectDictionary& od);

  uint8_t node_id() const { return node_; }
  NmtState nmt_state() const { return nmt_; }

  /// Boot: sends the boot-up message and enters pre-operational.
  void Start(BusTime now, CanFrameSink& out);
  /// Handles NMT, SYNC, RPDOs, SDO requests and the master's heartbeat.
  SlaveFrameEffect OnFrame(const CanFrame& frame, BusTime now, CanFrameSink& out);
  /// After the application updated its objects on SYNC: sends the TPDOs that are due.
  void SendSyncTpdos(CanFrameSink& out);
  /// Heartbeat producer, consumer timeout, SDO timeout.
  void Poll(BusTime now, CanFrameSink& out);

  /// Sends an EMCY and sets the error register 0x1001 (error code 0 clears it).
  void SendEmcy(uint16_t error_code, uint8_t error_register, CanFrameSink& out);
  /// True once after the heartbeat consumer of the master timed out.
  bool TakeConsumerTimeout();
  /// True while the monitored master's heartbeat is overdue (until it comes back).
  bool consumer_lost() const { return consumer_lost_; }

  /// Fault injection: stop producing heartbeats (everything else goes on).
  void SetHeartbeatMuted(bool muted) { heartbeat_muted_ = muted; }
  /// Fault injection: bus-off — neither transmits nor receives; timers keep running.
  void SetSilent(bool silent) { silent_ = silent; }
  bool silent() const { return silent_; }

 private:
  struct PendingRpdo {
    bool valid = false;
    std::array<int64_t, PdoMap::kMaxEntries> values{};
  };
  uint32_t CheckWrite(const OdEntry& e, int64_t v) const;
  PdoMap MapOf(uint16_t mapping_index) const;
  void Emit(const CanFrame& f, CanFrameSink& out);
  void Boot(BusTime now, CanFrameSink& out);
  void ApplyRpdo(int pdo, const PendingRpdo& values);

  uint8_t node_;
  ObjectDictionary& od_;
  SdoServer sdo_;
  NmtState nmt_ = NmtState::kBootUp;
  BusTime next_heartbeat_{};
  int64_t heartbeat_ms_ = 0;
  bool consumer_armed_ = false;
  bool consumer_lost_ = false;
  bool consumer_timeout_event_ = false;
  BusTime consumer_deadline_{};
  int64_t consumer_param_ = 0;
  bool heartbeat_muted_ = false;
  bool silent_ = false;
  std::array<PendingRpdo, 4> pending_{};
  std::array<int, 4> sync_counter_{};
};

}  // namespace exo::hw
