// CiA 402 statusword decoding, controlword commands, and the master's controlword sequence
// driving the drive-side transitions to Operation enabled, quick stop and fault reset.

#include "core/hw/cia402.h"

#include <QtTest>

using namespace exo::hw;
using S = Cia402State;
Q_DECLARE_METATYPE(exo::hw::Cia402State)

class Cia402Test : public QObject {
  Q_OBJECT

  // runs master (ControlwordToward) against drive (ApplyControlword) until `target` or 10 steps
  static int Drive(S& state, S target, uint16_t& cw, bool reset, int16_t qs_option = 6) {
    for (int step = 1; step <= 10; ++step) {
      const uint16_t next = ControlwordToward(state, target, cw, reset);
      state = ApplyControlword(state, next, cw, qs_option);
      cw = next;
      if (state == target) {
        return step;
      }
    }
    return -1;
  }

 private slots:
  void decodesStatusword_data() {
    QTest::addColumn<uint>("statusword");
    QTest::addColumn<S>("state");
    QTest::newRow("not ready") << 0x0000u << S::kNotReadyToSwitchOn;
    QTest::newRow("not ready, high bits") << 0xFF30u << S::kNotReadyToSwitchOn;
    QTest::newRow("switch on disabled") << 0x0040u << S::kSwitchOnDisabled;
    QTest::newRow("switch on disabled + qs bit") << 0x0060u << S::kSwitchOnDisabled;
    QTest::newRow("ready to switch on") << 0x0021u << S::kReadyToSwitchOn;
    QTest::newRow("ready + voltage + remote") << 0x0231u << S::kReadyToSwitchOn;
    QTest::newRow("switched on") << 0x0033u << S::kSwitchedOn;
    QTest::newRow("operation enabled") << 0x0037u << S::kOperationEnabled;
    QTest::newRow("op enabled, target reached, following") << 0x1637u << S::kOperationEnabled;
    QTest::newRow("quick stop active") << 0x0017u << S::kQuickStopActive;
    QTest::newRow("fault reaction active") << 0x001Fu << S::kFaultReactionActive;
    QTest::newRow("fault") << 0x0008u << S::kFault;
    QTest::newRow("fault + warning") << 0x0288u << S::kFault;
    QTest::newRow("invalid") << 0x0005u << S::kUnknown;
  }
  void decodesStatusword() {
    QFETCH(uint, statusword);
    QFETCH(S, state);
    QCOMPARE(DecodeStatusword(static_cast<uint16_t>(statusword)), state);
  }

  void statuswordRoundTrip() {
    for (S s : {S::kNotReadyToSwitchOn, S::kSwitchOnDisabled, S::kReadyToSwitchOn, S::kSwitchedOn,
                S::kOperationEnabled, S::kQuickStopActive, S::kFaultReactionActive, S::kFault}) {
      QCOMPARE(DecodeStatusword(StatuswordOf(s) | kSwRemote | kSwTargetReached), s);
    }
  }

  void decodesControlword_data() {
    QTest::addColumn<uint>("controlword");
    QTest::addColumn<int>("command");
    QTest::newRow("shutdown 0x06") << 0x06u << int(Cia402Command::kShutdown);
    QTest::newRow("shutdown 0x0E") << 0x0Eu << int(Cia402Command::kShutdown);
    QTest::newRow("switch on 0x07") << 0x07u << int(Cia402Command::kSwitchOn);
    QTest::newRow("enable 0x0F") << 0x0Fu << int(Cia402Command::kEnableOperation);
    QTest::newRow("disable voltage 0x00") << 0x00u << int(Cia402Command::kDisableVoltage);
    QTest::newRow("disable voltage 0x0D") << 0x0Du << int(Cia402Command::kDisableVoltage);
    QTest::newRow("quick stop 0x02") << 0x02u << int(Cia402Command::kQuickStop);
    QTest::newRow("quick stop 0x0B") << 0x0Bu << int(Cia402Command::kQuickStop);
  }
  void decodesControlword() {
    QFETCH(uint, controlword);
    QFETCH(int, command);
    QCOMPARE(int(DecodeControlword(static_cast<uint16_t>(controlword))), command);
  }

  void enableSequence() {
    S state = S::kSwitchOnDisabled;
    uint16_t cw = 0;
    QCOMPARE(ControlwordToward(state, S::kOperationEnabled, cw, false), uint16_t(0x06));
    QCOMPARE(Drive(state, S::kOperationEnabled, cw, false), 3);  // shutdown, switch on, enable
    QCOMPARE(cw, uint16_t(0x0F));
    // and back down
    QCOMPARE(Drive(state, S::kSwitchedOn, cw, false), 1);
    QCOMPARE(Drive(state, S::kReadyToSwitchOn, cw, false), 1);
    QCOMPARE(Drive(state, S::kSwitchOnDisabled, cw, false), 1);
  }

  void waitsInTransientStates() {
    QCOMPARE(ControlwordToward(S::kNotReadyToSwitchOn, S::kOperationEnabled, 0x06, false),
             uint16_t(0));
    QCOMPARE(ControlwordToward(S::kFaultReactionActive, S::kOperationEnabled, 0x0F, true),
             uint16_t(0));
  }

  void quickStopAndReturn() {
    S state = S::kOperationEnabled;
    uint16_t cw = 0x0F;
    QCOMPARE(Drive(state, S::kQuickStopActive, cw, false), 1);
    QCOMPARE(cw, uint16_t(0x02));
    // option 6 stays in quick stop active: transition 16 back to enabled
    QCOMPARE(Drive(state, S::kOperationEnabled, cw, false, 6), 1);
    // option 2: enable operation does not leave quick stop; disable voltage does
    state = S::kQuickStopActive;
    QCOMPARE(ApplyControlword(state, 0x0F, 0x02, 2), S::kQuickStopActive);
    QCOMPARE(ApplyControlword(state, 0x00, 0x02, 2), S::kSwitchOnDisabled);
  }

  void faultNeedsResetEdge() {
    S state = S::kFault;
    uint16_t cw = 0x0F;
    QCOMPARE(Drive(state, S::kOperationEnabled, cw, false), -1);  // no reset: stays
    QCOMPARE(state, S::kFault);
    QCOMPARE(ApplyControlword(S::kFault, 0x80, 0x80, 6), S::kFault);  // level, no edge
    QCOMPARE(ControlwordToward(S::kFault, S::kOperationEnabled, 0x00, true), uint16_t(0x80));
    QCOMPARE(ControlwordToward(S::kFault, S::kOperationEnabled, 0x80, true), uint16_t(0x00));
    state = S::kFault;
    cw = 0x80;  // bit 7 already high: the master first drops it, then raises it
    QCOMPARE(Drive(state, S::kOperationEnabled, cw, true), 5);
  }

  void enableOperationFromReadyDoesBothTransitions() {
    QCOMPARE(ApplyControlword(S::kReadyToSwitchOn, 0x0F, 0x06, 6), S::kOperationEnabled);
    QCOMPARE(ApplyControlword(S::kSwitchOnDisabled, 0x0F, 0x00, 6), S::kSwitchOnDisabled);
  }

  void names() {
    QCOMPARE(Cia402StateName(S::kOperationEnabled), std::string_view("Operation enabled"));
    QCOMPARE(Cia402StateName(S::kSwitchOnDisabled), std::string_view("Switch on disabled"));
    QCOMPARE(Cia402StateName(S::kFaultReactionActive), std::string_view("Fault reaction active"));
  }
};

QTEST_GUILESS_MAIN(Cia402Test)
#include "cia402_test.moc"
