// SDO frames (CiA 301 §7.2.4.3) byte by byte, the abort table, and client <-> server transfers
// (expedited, segmented, toggle bit, timeouts, aborts) without a bus.

#include <QtTest>

#include "core/hw/canopen_slave.h"
#include "core/hw/cob_id.h"
#include "core/hw/object_dictionary.h"
#include "core/hw/sdo_abort.h"
#include "core/hw/sdo_client.h"
#include "core/hw/sdo_codec.h"
#include "core/hw/sdo_server.h"

using namespace exo::hw;
using namespace std::chrono_literals;

namespace {

// "id:len:data" as hex, e.g. "605:8:4008100000000000"
QByteArray Show(const CanFrame& f) {
  return QByteArray::number(f.id, 16) + ":" + QByteArray::number(f.len) + ":" +
         QByteArray(reinterpret_cast<const char*>(f.data.data()), f.len).toHex();
}

CanFrame FromHex(uint32_t id, const char* hex) {
  const QByteArray b = QByteArray::fromHex(hex);
  CanFrame f;
  f.id = id;
  f.len = static_cast<uint8_t>(b.size());
  std::memcpy(f.data.data(), b.constData(), f.len);
  return f;
}

std::vector<uint8_t> Bytes(const QByteArray& b) { return {b.begin(), b.end()}; }

// runs a transfer between client and server until neither has anything to send
struct Exchange {
  int requests = 0;
  SdoResult result;
};
Exchange Run(SdoClient& client, SdoServer& server, CanFrame first) {
  Exchange x;
  const BusTime t = BusClock::now();
  std::optional<CanFrame> request = first;
  while (request) {
    ++x.requests;
    const std::optional<CanFrame> reply = server.OnRequest(*request, t);
    if (!reply) {
      break;
    }
    request = client.OnResponse(*reply, t);
  }
  x.result = client.TakeResult().value_or(SdoResult{});
  return x;
}

ObjectDictionary TestDictionary() {
  ObjectDictionary od;
  od.AddNumber(0x1017, 0, OdType::kU16, OdAccess::kReadWrite, 0);
  od.AddNumber(0x1000, 0, OdType::kU32, OdAccess::kConst, 0x00020192);
  od.AddNumber(0x1018, 0, OdType::kU8, OdAccess::kConst, 1);
  od.AddNumber(0x1018, 1, OdType::kU32, OdAccess::kReadOnly, 0xE60);
  od.AddNumber(0x3000, 0, OdType::kU8, OdAccess::kReadWrite, 15, false, 10, 20);
  od.AddNumber(0x3001, 0, OdType::kU16, OdAccess::kWriteOnly, 0);
  od.AddNumber(0x3002, 0, OdType::kI32, OdAccess::kReadWrite, -5);
  od.AddString(0x2000, 0, OdAccess::kReadWrite, "");
  od.AddString(0x1008, 0, OdAccess::kConst, "ExoBalance sim drive right_hip");
  return od;
}

}  // namespace

class SdoTest : public QObject {
  Q_OBJECT

 private slots:
  void encodesFrames_data() {
    QTest::addColumn<QByteArray>("frame");
    QTest::addColumn<QByteArray>("expected");
    const uint8_t hb[] = {0x64, 0x00};
    const uint8_t consumer[] = {0xFA, 0x00, 0x7F, 0x00};
    const uint8_t mode[] = {0x08};
    const uint8_t seg7[] = {'E', 'x', 'o', 'B', 'a', 'l', 'a'};
    const uint8_t seg3[] = {'n', 'c', 'e'};
    const uint8_t devtype[] = {0x92, 0x01, 0x02, 0x00};
    QTest::newRow("initiate upload")
        << Show(sdo::InitiateUpload(5, 0x1008, 0)) << QByteArray("605:8:4008100000000000");
    QTest::newRow("expedited download 2 bytes")
        << Show(sdo::InitiateDownload(1, 0x1017, 0, hb, 2)) << QByteArray("601:8:2b17100064000000");
    QTest::newRow("expedited download 4 bytes")
        << Show(sdo::InitiateDownload(1, 0x1016, 1, consumer, 4))
        << QByteArray("601:8:23161001fa007f00");
    QTest::newRow("expedited download 1 byte") << Show(sdo::InitiateDownload(3, 0x6060, 0, mode, 1))
                                               << QByteArray("603:8:2f60600008000000");
    QTest::newRow("segmented download initiate")
        << Show(sdo::InitiateDownload(1, 0x2000, 0, seg7, 10))
        << QByteArray("601:8:210020000a000000");
    QTest::newRow("empty value is segmented") << Show(sdo::InitiateDownload(1, 0x2000, 0, seg7, 0))
                                              << QByteArray("601:8:2100200000000000");
    QTest::newRow("download segment t0 7 bytes")
        << Show(sdo::DownloadSegment(1, false, seg7, 7, false))
        << QByteArray("601:8:00" + QByteArray("ExoBala").toHex());
    QTest::newRow("download segment t1 last 3 bytes")
        << Show(sdo::DownloadSegment(1, true, seg3, 3, true))
        << QByteArray("601:8:196e636500000000");
    QTest::newRow("upload segment request t1")
        << Show(sdo::UploadSegment(2, true)) << QByteArray("602:8:7000000000000000");
    QTest::newRow("client abort") << Show(sdo::Abort(SdoRxCobId(4), 0x2000, 0, 0x06020000))
                                  << QByteArray("604:8:8000200000000206");
    QTest::newRow("expedited upload response")
        << Show(sdo::InitiateUploadResponse(5, 0x1000, 0, devtype, 4))
        << QByteArray("585:8:4300100092010200");
    QTest::newRow("segmented upload response")
        << Show(sdo::InitiateUploadResponse(5, 0x1008, 0, nullptr, 27))
        << QByteArray("585:8:410810001b000000");
    QTest::newRow("upload segment t1 last 2 bytes")
        << Show(sdo::UploadSegmentResponse(5, true, seg3, 2, true))
        << QByteArray("585:8:1b6e630000000000");
    QTest::newRow("download response") << Show(sdo::InitiateDownloadResponse(1, 0x1017, 0))
                                       << QByteArray("581:8:6017100000000000");
    QTest::newRow("download segment response t1")
        << Show(sdo::DownloadSegmentResponse(1, true)) << QByteArray("581:8:3000000000000000");
  }
  void encodesFrames() {
    QFETCH(QByteArray, frame);
    QFETCH(QByteArray, expected);
    QCOMPARE(frame, expected);
  }

  void decodesFrames() {
    auto up = sdo::DecodeResponse(FromHex(0x585, "4b17100064000000"));  // expedited, 2 bytes
    QVERIFY(up);
    QCOMPARE(up->command, uint8_t(sdo::ServerCommand::kInitiateUpload));
    QCOMPARE(up->index, uint16_t(0x1017));
    QVERIFY(up->expedited && up->size_indicated);
    QCOMPARE(up->data_len, uint8_t(2));
    QCOMPARE(up->data[0], uint8_t(0x64));

    auto seg = sdo::DecodeResponse(FromHex(0x585, "1b6e630000000000"));
    QVERIFY(seg);
    QVERIFY(seg->toggle && seg->last);
    QCOMPARE(seg->data_len, uint8_t(2));

    auto abort = sdo::DecodeResponse(FromHex(0x585, "8000200000000206"));
    QVERIFY(abort);
    QCOMPARE(abort->command, uint8_t(sdo::ServerCommand::kAbort));
    QCOMPARE(abort->abort_code, 0x06020000u);

    auto req = sdo::DecodeRequest(FromHex(0x601, "23161001fa007f00"));
    QVERIFY(req && req->expedited);
    QCOMPARE(req->subindex, uint8_t(1));
    QCOMPARE(req->data_len, uint8_t(4));
  }

  void rejectsMalformed_data() {
    QTest::addColumn<uint>("id");
    QTest::addColumn<QByteArray>("hex");
    QTest::addColumn<bool>("request");
    QTest::newRow("short frame") << 0x601u << QByteArray("4008100000") << true;
    QTest::newRow("block transfer ccs 6") << 0x601u << QByteArray("c008100000000000") << true;
    QTest::newRow("request on response cob") << 0x581u << QByteArray("4008100000000000") << true;
    QTest::newRow("response on request cob") << 0x601u << QByteArray("4300100092010200") << false;
    QTest::newRow("scs 5") << 0x581u << QByteArray("a000000000000000") << false;
  }
  void rejectsMalformed() {
    QFETCH(uint, id);
    QFETCH(QByteArray, hex);
    QFETCH(bool, request);
    const CanFrame f = FromHex(id, hex.constData());
    QVERIFY(!(request ? sdo::DecodeRequest(f) : sdo::DecodeResponse(f)));
  }

  void abortTexts_data() {
    QTest::addColumn<uint>("code");
    QTest::addColumn<QString>("text");
    QTest::newRow("toggle") << 0x05030000u << "Toggle bit not alternated";
    QTest::newRow("timeout") << 0x05040000u << "SDO protocol timed out";
    QTest::newRow("command") << 0x05040001u
                             << "Client/server command specifier not valid or unknown";
    QTest::newRow("write only") << 0x06010001u << "Attempt to read a write only object";
    QTest::newRow("read only") << 0x06010002u << "Attempt to write a read only object";
    QTest::newRow("no object") << 0x06020000u << "Object does not exist in the object dictionary";
    QTest::newRow("not mappable") << 0x06040041u << "Object cannot be mapped to the PDO";
    QTest::newRow("pdo length")
        << 0x06040042u << "Number and length of objects to be mapped would exceed PDO length";
    QTest::newRow("length too high")
        << 0x06070012u << "Data type does not match, length of service parameter too high";
    QTest::newRow("no sub-index") << 0x06090011u << "Sub-index does not exist";
    QTest::newRow("value too high")
        << 0x06090031u << "Value of parameter written too high (download only)";
    QTest::newRow("general") << 0x08000000u << "General error";
    QTest::newRow("device state")
        << 0x08000022u
        << "Data cannot be transferred or stored to the application because "
           "of the present device state";
    QTest::newRow("unknown") << 0x12345678u << "Unknown abort code";
  }
  void abortTexts() {
    QFETCH(uint, code);
    QFETCH(QString, text);
    QCOMPARE(QString::fromStdString(std::string(sdo::AbortCodeText(code))), text);
    QVERIFY(QString::fromStdString(sdo::DescribeAbort(code))
                .startsWith(
                    QString("0x%1 ").arg(code, 8, 16, QChar('0')).toUpper().replace("0X", "0x")));
  }

  // write a value of every length around the expedited / segment boundaries and read it back
  void roundTrips_data() {
    QTest::addColumn<int>("length");
    QTest::addColumn<int>("download_requests");
    for (int n : {0, 1, 4, 5, 7, 8, 14, 15, 40}) {
      const int requests = sdo::IsExpedited(n) ? 1 : 1 + std::max(1, (n + 6) / 7);
      QTest::newRow(qPrintable(QString("%1 bytes").arg(n))) << n << requests;
    }
  }
  void roundTrips() {
    QFETCH(int, length);
    QFETCH(int, download_requests);
    ObjectDictionary od = TestDictionary();
    SdoServer server(7, od);
    SdoClient client(7, 100ms);
    std::vector<uint8_t> value(static_cast<std::size_t>(length));
    for (int i = 0; i < length; ++i) {
      value[i] = static_cast<uint8_t>('a' + i % 26);
    }
    Exchange w = Run(client, server, client.StartDownload(0x2000, 0, value, BusClock::now()));
    QVERIFY2(w.result.ok, w.result.message.c_str());
    QCOMPARE(w.requests, download_requests);
    QCOMPARE(od.GetString(0x2000, 0), std::string(value.begin(), value.end()));
    Exchange r = Run(client, server, client.StartUpload(0x2000, 0, BusClock::now()));
    QVERIFY2(r.result.ok, r.result.message.c_str());
    QCOMPARE(r.result.data, value);
  }

  void readsNumbersAndSegmentedName() {
    ObjectDictionary od = TestDictionary();
    SdoServer server(7, od);
    SdoClient client(7, 100ms);
    Exchange r = Run(client, server, client.StartUpload(0x3002, 0, BusClock::now()));
    QVERIFY(r.result.ok);
    QCOMPARE(r.requests, 1);
    QCOMPARE(r.result.AsSigned(), int64_t(-5));
    Exchange name = Run(client, server, client.StartUpload(0x1008, 0, BusClock::now()));
    QVERIFY(name.result.ok);
    QCOMPARE(name.result.AsString(), std::string("ExoBalance sim drive right_hip"));
    QCOMPARE(name.requests, 1 + 5);  // 30 bytes: 5 segments
  }

  void serverAborts_data() {
    QTest::addColumn<bool>("write");
    QTest::addColumn<uint>("index");
    QTest::addColumn<uint>("sub");
    QTest::addColumn<QByteArray>("value");
    QTest::addColumn<uint>("abort");
    QTest::newRow("no object") << false << 0x2001u << 0u << QByteArray() << 0x06020000u;
    QTest::newRow("no sub-index") << false << 0x1018u << 7u << QByteArray() << 0x06090011u;
    QTest::newRow("read write-only") << false << 0x3001u << 0u << QByteArray() << 0x06010001u;
    QTest::newRow("write const") << true << 0x1000u << 0u << QByteArray("\x01\x02\x03\x04", 4)
                                 << 0x06010002u;
    QTest::newRow("too long") << true << 0x1017u << 0u << QByteArray("\x01\x02\x03\x04", 4)
                              << 0x06070012u;
    QTest::newRow("too short") << true << 0x1017u << 0u << QByteArray("\x01", 1) << 0x06070013u;
    QTest::newRow("below range") << true << 0x3000u << 0u << QByteArray("\x05", 1) << 0x06090032u;
    QTest::newRow("above range") << true << 0x3000u << 0u << QByteArray("\x1e", 1) << 0x06090031u;
    QTest::newRow("write missing") << true << 0x2001u << 0u << QByteArray("\x01", 1) << 0x06020000u;
  }
  void serverAborts() {
    QFETCH(bool, write);
    QFETCH(uint, index);
    QFETCH(uint, sub);
    QFETCH(QByteArray, value);
    QFETCH(uint, abort);
    ObjectDictionary od = TestDictionary();
    SdoServer server(7, od);
    SdoClient client(7, 100ms);
    const BusTime t = BusClock::now();
    const CanFrame first =
        write ? client.StartDownload(uint16_t(index), uint8_t(sub), Bytes(value), t)
              : client.StartUpload(uint16_t(index), uint8_t(sub), t);
    Exchange x = Run(client, server, first);
    QVERIFY(!x.result.ok);
    QCOMPARE(x.result.abort_code, abort);
    QVERIFY2(x.result.message.find(std::string(sdo::AbortCodeText(abort))) != std::string::npos,
             x.result.message.c_str());
    QVERIFY(od.GetString(0x2000, 0).empty());
    QCOMPARE(od.Get(0x3000, 0), int64_t(15));  // an aborted write changes nothing
  }

  void pdoMappingRules() {
    ObjectDictionary od;
    SlaveIdentity id;
    id.node_id = 7;
    PdoMap rx;
    rx.Add({0x6040, 0, 16});
    id.default_rpdo = {rx};
    CanOpenSlave::AddCommunicationObjects(od, id);
    od.AddNumber(0x6040, 0, OdType::kU16, OdAccess::kReadWrite, 0, true);
    od.AddNumber(0x6064, 0, OdType::kI32, OdAccess::kReadOnly, 0, true);
    od.AddNumber(0x3002, 0, OdType::kU32, OdAccess::kReadWrite, 0, false);
    od.AddNumber(0x607A, 0, OdType::kI32, OdAccess::kReadWrite, 0, true);
    CanOpenSlave slave(7, od);
    auto write = [&](uint16_t index, uint8_t sub, uint32_t v, std::size_t n) {
      const std::vector<uint8_t> b = LittleEndianBytes(v, n);
      return od.WriteBytes(index, sub, b.data(), b.size());
    };
    QCOMPARE(write(0x1600, 1, 0x607A0020, 4), sdo::kAbortDeviceState);  // PDO still valid
    QCOMPARE(write(0x1400, 1, 0x80000207, 4), 0u);                      // disable RPDO1
    QCOMPARE(write(0x1600, 1, 0x607A0020, 4), sdo::kAbortDeviceState);  // sub 0 not yet 0
    QCOMPARE(write(0x1600, 0, 0, 1), 0u);
    QCOMPARE(write(0x1600, 1, 0x20010010, 4), sdo::kAbortNoObject);
    QCOMPARE(write(0x1600, 1, 0x30020020, 4), sdo::kAbortNotMappable);  // not mappable
    QCOMPARE(write(0x1600, 1, 0x60640020, 4), sdo::kAbortNotMappable);  // RPDO needs writable
    QCOMPARE(write(0x1600, 1, 0x607A0010, 4), sdo::kAbortNotMappable);  // wrong length
    QCOMPARE(write(0x1600, 1, 0x607A0020, 4), 0u);
    QCOMPARE(write(0x1600, 2, 0x607A0020, 4), 0u);
    QCOMPARE(write(0x1600, 3, 0x60400010, 4), 0u);
    QCOMPARE(write(0x1600, 0, 3, 1), sdo::kAbortPdoLength);  // 80 bits
    QCOMPARE(write(0x1600, 0, 2, 1), 0u);
    QCOMPARE(write(0x1400, 2, 241, 1), sdo::kAbortValueRange);
    QCOMPARE(write(0x1400, 1, 0x00000207, 4), 0u);                     // enable again
    QCOMPARE(write(0x1400, 1, 0x00000208, 4), sdo::kAbortValueRange);  // valid: no new id
  }

  void clientDetectsToggleError() {
    SdoClient client(5, 100ms);
    const BusTime t = BusClock::now();
    client.StartUpload(0x1008, 0, t);
    auto next = client.OnResponse(sdo::InitiateUploadResponse(5, 0x1008, 0, nullptr, 20), t);
    QVERIFY(next);
    QCOMPARE(Show(*next), QByteArray("605:8:6000000000000000"));
    const uint8_t seg[7] = {'a', 'b', 'c', 'd', 'e', 'f', 'g'};
    auto abort = client.OnResponse(sdo::UploadSegmentResponse(5, true, seg, 7, false), t);
    QVERIFY(abort);
    QCOMPARE(Show(*abort), QByteArray("605:8:8008100000000305"));
    const SdoResult r = client.TakeResult().value();
    QVERIFY(!r.ok);
    QCOMPARE(r.abort_code, sdo::kAbortToggleBit);
    QVERIFY(r.message.find("Toggle bit not alternated") != std::string::npos);
  }

  void serverDetectsToggleError() {
    ObjectDictionary od = TestDictionary();
    SdoServer server(7, od);
    const uint8_t data[7] = {1, 2, 3, 4, 5, 6, 7};
    const BusTime t = BusClock::now();
    QVERIFY(server.OnRequest(sdo::InitiateDownload(7, 0x2000, 0, data, 10), t));
    auto reply = server.OnRequest(sdo::DownloadSegment(7, true, data, 7, false), t);
    QVERIFY(reply);
    QCOMPARE(sdo::DecodeResponse(*reply)->abort_code, sdo::kAbortToggleBit);
  }

  void clientTimesOutAndAborts() {
    SdoClient client(9, 100ms);
    const BusTime t = BusClock::now();
    client.StartUpload(0x1000, 0, t);
    QVERIFY(!client.CheckTimeout(t + 99ms));
    QVERIFY(client.Busy());
    auto abort = client.CheckTimeout(t + 101ms);
    QVERIFY(abort);
    QCOMPARE(Show(*abort), QByteArray("609:8:8000100000000405"));
    const SdoResult r = client.TakeResult().value();
    QVERIFY(r.timed_out && !r.ok);
    QCOMPARE(r.abort_code, sdo::kAbortTimeout);
    QVERIFY2(r.message.find("node 9 SDO read 0x1000:00") == 0, r.message.c_str());
    QVERIFY(!client.Busy());
  }

  void serverDropsStalledTransfer() {
    ObjectDictionary od = TestDictionary();
    SdoServer server(7, od, 500ms);
    const BusTime t = BusClock::now();
    QVERIFY(server.OnRequest(sdo::InitiateUpload(7, 0x1008, 0), t));
    QVERIFY(!server.CheckTimeout(t + 400ms));
    auto abort = server.CheckTimeout(t + 501ms);
    QVERIFY(abort);
    QCOMPARE(sdo::DecodeResponse(*abort)->abort_code, sdo::kAbortTimeout);
    // the next segment request is now out of sequence
    auto reply = server.OnRequest(sdo::UploadSegment(7, false), t + 600ms);
    QCOMPARE(sdo::DecodeResponse(*reply)->abort_code, sdo::kAbortCommand);
  }
};

QTEST_GUILESS_MAIN(SdoTest)
#include "sdo_test.moc"
