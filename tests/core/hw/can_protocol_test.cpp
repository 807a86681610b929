// COB-IDs, NMT and heartbeat frames, EMCY decoding, PDO packing and the sensor frame layout.

#include <QtTest>

#include "core/hw/cob_id.h"
#include "core/hw/emcy.h"
#include "core/hw/heartbeat_consumer.h"
#include "core/hw/nmt.h"
#include "core/hw/pdo_mapping.h"
#include "core/hw/sensor_frames.h"

using namespace exo::hw;
using namespace std::chrono_literals;

class CanProtocolTest : public QObject {
  Q_OBJECT

 private slots:
  void decodesCobIds_data() {
    QTest::addColumn<uint>("id");
    QTest::addColumn<int>("function");
    QTest::addColumn<int>("node");
    QTest::addColumn<int>("pdo");
    QTest::newRow("nmt") << 0x000u << int(CobFunction::kNmt) << 0 << -1;
    QTest::newRow("sync") << 0x080u << int(CobFunction::kSync) << 0 << -1;
    QTest::newRow("emcy 1") << 0x081u << int(CobFunction::kEmcy) << 1 << -1;
    QTest::newRow("tpdo1 3") << 0x183u << int(CobFunction::kTpdo) << 3 << 0;
    QTest::newRow("tpdo2 0x20") << 0x2A0u << int(CobFunction::kTpdo) << 0x20 << 1;
    QTest::newRow("rpdo1 4") << 0x204u << int(CobFunction::kRpdo) << 4 << 0;
    QTest::newRow("rpdo4 127") << 0x57Fu << int(CobFunction::kRpdo) << 127 << 3;
    QTest::newRow("sdo tx") << 0x585u << int(CobFunction::kSdoTx) << 5 << -1;
    QTest::newRow("sdo rx") << 0x605u << int(CobFunction::kSdoRx) << 5 << -1;
    QTest::newRow("heartbeat") << 0x77Fu << int(CobFunction::kHeartbeat) << 127 << -1;
    QTest::newRow("29-bit") << 0x1000u << int(CobFunction::kUnknown) << 0 << -1;
    QTest::newRow("lss 0x7E5") << 0x7E5u << int(CobFunction::kUnknown) << 0 << -1;
  }
  void decodesCobIds() {
    QFETCH(uint, id);
    QFETCH(int, function);
    QFETCH(int, node);
    QFETCH(int, pdo);
    const CobInfo c = DecodeCobId(id);
    QCOMPARE(int(c.function), function);
    QCOMPARE(int(c.node), node);
    QCOMPARE(c.pdo, pdo);
  }

  void buildsCobIds() {
    QCOMPARE(TpdoCobId(1, 3), 0x283u);
    QCOMPARE(RpdoCobId(0, 1), 0x201u);
    QCOMPARE(SdoTxCobId(2), 0x582u);
    QCOMPARE(SdoRxCobId(2), 0x602u);
    QCOMPARE(HeartbeatCobId(127), 0x77Fu);
    QCOMPARE(EmcyCobId(4), 0x84u);
  }

  void nmtAndHeartbeat() {
    const CanFrame start = NmtFrame(NmtCommand::kStart, 3);
    QCOMPARE(start.id, 0u);
    QCOMPARE(start.len, uint8_t(2));
    QCOMPARE(start.data[0], uint8_t(0x01));
    QCOMPARE(start.data[1], uint8_t(3));
    const auto req = DecodeNmt(NmtFrame(NmtCommand::kResetCommunication, 0));
    QVERIFY(req && req->command == NmtCommand::kResetCommunication);
    QVERIFY(Addresses(*req, 5));
    QVERIFY(!Addresses(*DecodeNmt(start), 4));
    QVERIFY(!DecodeNmt(CanFrame::Make(0, {0x03, 1})));  // unknown command
    QCOMPARE(DecodeHeartbeat(HeartbeatFrame(2, NmtState::kPreOperational)),
             std::optional(NmtState::kPreOperational));
    QCOMPARE(DecodeHeartbeat(CanFrame::Make(0x702, {0x00})), std::optional(NmtState::kBootUp));
    QVERIFY(!DecodeHeartbeat(CanFrame::Make(0x702, {0x12})));
    QVERIFY(!DecodeHeartbeat(CanFrame::Make(0x602, {0x05})));
  }

  void heartbeatConsumer() {
    HeartbeatConsumer c(250ms);
    const BusTime t = BusClock::now();
    QVERIFY(!c.CheckLost(t + 10s));  // not monitored before the first heartbeat
    c.OnHeartbeat(NmtState::kOperational, t);
    QVERIFY(!c.CheckLost(t + 250ms));
    QVERIFY(c.CheckLost(t + 251ms));
    QVERIFY(!c.CheckLost(t + 300ms));  // reported once
    QVERIFY(c.lost());
    QVERIFY(c.OnHeartbeat(NmtState::kOperational, t + 400ms));  // recovery reported
    QVERIFY(!c.lost());
  }

  void decodesEmcy_data() {
    QTest::addColumn<QByteArray>("payload");
    QTest::addColumn<uint>("code");
    QTest::addColumn<uint>("reg");
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("klass");
    QTest::newRow("over-current") << QByteArray::fromHex("1023030000000000") << 0x2310u << 0x03u
                                  << "Continuous over-current"
                                  << "Current, device output side";
    QTest::newRow("heartbeat") << QByteArray::fromHex("3081110000000000") << 0x8130u << 0x11u
                               << "Life guard error or heartbeat error"
                               << "Communication";
    QTest::newRow("following error") << QByteArray::fromHex("1186210000000000") << 0x8611u << 0x21u
                                     << "Following error (position control)"
                                     << "Position controller";
    QTest::newRow("drive temperature")
        << QByteArray::fromHex("10430900") << 0x4310u << 0x09u << "Excess temperature drive"
        << "Drive temperature";
    QTest::newRow("reset") << QByteArray::fromHex("0000000000000000") << 0x0000u << 0x00u
                           << "Error reset or no error"
                           << "Error reset or no error";
    QTest::newRow("unknown mains")
        << QByteArray::fromHex("1131040000000000") << 0x3111u << 0x04u << "Mains voltage"
        << "Mains voltage";
    QTest::newRow("device specific")
        << QByteArray::fromHex("42ff810000000000") << 0xFF42u << 0x81u << "Device specific"
        << "Device specific";
  }
  void decodesEmcy() {
    QFETCH(QByteArray, payload);
    QFETCH(uint, code);
    QFETCH(uint, reg);
    QFETCH(QString, text);
    QFETCH(QString, klass);
    CanFrame f;
    f.id = 0x83;
    f.len = static_cast<uint8_t>(payload.size());
    std::memcpy(f.data.data(), payload.constData(), f.len);
    const auto m = DecodeEmcy(f);
    QVERIFY(m);
    QCOMPARE(m->node, uint8_t(3));
    QCOMPARE(uint(m->error_code), code);
    QCOMPARE(uint(m->error_register), reg);
    QCOMPARE(QString::fromStdString(std::string(EmcyCodeText(m->error_code))), text);
    QCOMPARE(QString::fromStdString(std::string(EmcyCodeClass(m->error_code))), klass);
  }

  void describesEmcy() {
    const auto m = DecodeEmcy(EncodeEmcy(2, 0x2310, kErrGeneric | kErrCurrent));
    QVERIFY(m);
    QCOMPARE(
        DescribeEmcy(*m),
        std::string("node 2 EMCY 0x2310 Continuous over-current (register: generic, current)"));
    QCOMPARE(ErrorRegisterText(0), std::string("none"));
    QVERIFY(!DecodeEmcy(CanFrame::Make(0x80, {0x10, 0x23, 0x01})));  // SYNC id
    QVERIFY(!DecodeEmcy(CanFrame::Make(0x82, {0x10, 0x23})));        // too short
  }

  void packsPdos_data() {
    QTest::addColumn<QStringList>("entries");
    QTest::addColumn<QList<qlonglong>>("values");
    QTest::addColumn<QByteArray>("bytes");
    QTest::newRow("controlword + target")
        << QStringList{"6040:00/16", "607A:00/32"} << QList<qlonglong>{0x000F, -2}
        << QByteArray::fromHex("0f00feffffff");
    QTest::newRow("target + velocity")
        << QStringList{"607A:00/32", "60FF:00/32"} << QList<qlonglong>{130382, -65536}
        << QByteArray::fromHex("4efd01000000ffff");
    QTest::newRow("status + position + torque")
        << QStringList{"6064:00/32", "6041:00/16", "6077:00/16"}
        << QList<qlonglong>{-1, 0x1637, -1000} << QByteArray::fromHex("ffffffff371618fc");
    QTest::newRow("bit fields") << QStringList{"2000:01/1", "2000:02/3", "2000:03/4"}
                                << QList<qlonglong>{1, 5, 0xA} << QByteArray::fromHex("ab");
  }
  void packsPdos() {
    QFETCH(QStringList, entries);
    QFETCH(QList<qlonglong>, values);
    QFETCH(QByteArray, bytes);
    PdoMap map;
    for (const QString& e : entries) {
      bool ok = false;
      const uint16_t index = static_cast<uint16_t>(e.left(4).toUInt(&ok, 16));
      const uint8_t sub = static_cast<uint8_t>(e.mid(5, 2).toUInt(&ok, 16));
      const uint8_t bits = static_cast<uint8_t>(e.mid(8).toUInt());
      QVERIFY(map.Add({index, sub, bits}));
    }
    std::array<int64_t, 8> in{};
    for (int i = 0; i < values.size(); ++i) {
      in[i] = values[i];
    }
    std::array<uint8_t, 8> out{};
    const uint8_t n = PackPdo(map, in.data(), out.data());
    QCOMPARE(QByteArray(reinterpret_cast<const char*>(out.data()), n).toHex(), bytes.toHex());
    std::array<uint64_t, 8> raw{};
    QVERIFY(UnpackPdo(map, out.data(), n, raw.data()));
    for (int i = 0; i < values.size(); ++i) {
      const int bits = map.entries[i].bits;
      const int64_t back = values[i] < 0 ? SignExtend(raw[i], bits) : int64_t(raw[i]);
      QCOMPARE(back, int64_t(values[i]));
    }
    QVERIFY(!UnpackPdo(map, out.data(), static_cast<uint8_t>(n - 1), raw.data()));
  }

  void mappingEntries() {
    QCOMPARE(EncodeMappingEntry({0x607A, 0, 32}), 0x607A0020u);
    QCOMPARE(DecodeMappingEntry(0x60410010), (PdoEntry{0x6041, 0, 16}));
    PdoMap map;
    QVERIFY(map.Add({0x607A, 0, 32}));
    QVERIFY(map.Add({0x60FF, 0, 32}));
    QVERIFY(!map.Add({0x6040, 0, 16}));  // 80 bits
    QCOMPARE(map.Describe(), std::string("0x607A:00/32 0x60FF:00/32"));
    QCOMPARE(map.Bytes(), uint8_t(8));
  }

  void sensorFrames() {
    // insole: 0.1 kPa per bit, u16
    InsoleReading r;
    QVERIFY(DecodeInsolePdo(1, CanFrame::Make(0x2A0, {0xE8, 0x03, 0xFF, 0xFF}), r));
    QCOMPARE(r.cells, 6);
    QCOMPARE(r.pressure_kpa[4], 100.0);
    QCOMPARE(r.pressure_kpa[5], 6553.5);
    QVERIFY(!DecodeInsolePdo(0, CanFrame::Make(0x1A0, {0x01}), r));
    QCOMPARE(PressureToRaw(-3.0), uint16_t(0));
    QCOMPARE(PressureToRaw(123.44), uint16_t(1234));
    QCOMPARE(InsolePdoMap(0, 8).count, uint8_t(4));
    QCOMPARE(InsolePdoMap(1, 6).count, uint8_t(2));
    QCOMPARE(InsolePdoMap(1, 4).count, uint8_t(0));
    // cuff: fx fy fz i16 0.1 N, sequence, status
    const auto c = DecodeCuffPdo(
        CanFrame::Make(0x1A2, {0xB8, 0x0B, 0x00, 0x00, 0x9C, 0xFF, 7, kCuffOverload}));
    QVERIFY(c);
    QCOMPARE(c->force_n[0], 300.0);
    QCOMPARE(c->force_n[2], -10.0);
    QCOMPARE(c->sequence, uint8_t(7));
    QCOMPARE(c->status, uint8_t(kCuffOverload));
    QCOMPARE(ForceToRaw(-5000.0), int16_t(-32767));
    QCOMPARE(CuffPdoMap().Bytes(), uint8_t(8));
  }
};

QTEST_GUILESS_MAIN(CanProtocolTest)
#include "can_protocol_test.moc"
