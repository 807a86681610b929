// Protocol editor: each invalid event or protocol field is refused with a message next to it
// and nothing is stored; a valid protocol is stored as JSON core/sim loads and as event rows.
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QtTest>

#include "core/sim/protocol.h"
#include "database/protocol_repository.h"
#include "tests/ui/ui_fixture.h"
#include "tests/ui/widget_input.h"
#include "ui/common/field_message.h"
#include "ui/protocols/event_form.h"
#include "ui/protocols/protocol_editor.h"

using namespace exo;
using test::child;
using test::retype;

namespace {

void choose(QComboBox* box, const QString& data) {
  const int i = box->findData(data);
  QVERIFY2(i >= 0, qPrintable(data));
  box->setCurrentIndex(i);
}

// what a clinician does to make one field invalid
enum class Edit {
  kZeroMagnitude, kNoSegment, kPhaseOne, kZeroDirection, kMagnitudeMaxBelow, kTimeMaxBelow,
  kPushWithoutDuration, kEmptyName
};

void apply(QWidget& editor, Edit edit) {
  switch (edit) {
    case Edit::kZeroMagnitude: retype(child<QDoubleSpinBox>(editor, "eventMagnitude"), QStringLiteral("0")); break;
    case Edit::kNoSegment:
      QTest::mouseClick(child<QCheckBox>(editor, "eventSegment_right_thigh"), Qt::LeftButton);
      break;
    case Edit::kPhaseOne:
      choose(child<QComboBox>(editor, "eventTrigger"), QStringLiteral("phase"));
      retype(child<QDoubleSpinBox>(editor, "eventTriggerValue"), QStringLiteral("1"));
      break;
    case Edit::kZeroDirection:
      for (const char* axis : {"eventDirectionX", "eventDirectionY", "eventDirectionZ"}) {
        retype(child<QDoubleSpinBox>(editor, axis), QStringLiteral("0"));
      }
      break;
    case Edit::kMagnitudeMaxBelow:
      QTest::mouseClick(child<QCheckBox>(editor, "eventRandomMagnitude"), Qt::LeftButton);
      retype(child<QDoubleSpinBox>(editor, "eventMagnitudeMax"), QStringLiteral("10"));
      break;
    case Edit::kTimeMaxBelow:
      QTest::mouseClick(child<QCheckBox>(editor, "eventRandomTime"), Qt::LeftButton);
      retype(child<QDoubleSpinBox>(editor, "eventTriggerValueMax"), QStringLiteral("0.5"));
      break;
    case Edit::kPushWithoutDuration:
      choose(child<QComboBox>(editor, "eventKind"), QStringLiteral("push"));
      retype(child<QDoubleSpinBox>(editor, "eventDuration"), QStringLiteral("0"));
      break;
    case Edit::kEmptyName: retype(child<QLineEdit>(editor, "protocolName"), QString()); break;
  }
}

// a valid one-event protocol typed into a new editor
void typeValidProtocol(ui::ProtocolEditor& editor) {
  ProtocolRecord blank;
  ProtocolEventRow e;
  e.kind = "interaction";
  e.trigger_kind = "time";
  e.trigger_value = 2.0;
  e.segment = "right_thigh";
  e.magnitude_n = 40;
  blank.events = {e};
  editor.setProtocol(blank);
  retype(child<QLineEdit>(editor, "protocolName"), QStringLiteral("Thigh push at 2 s"));
}

}  // namespace

class ProtocolEditorTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { test::useCLocale(); }

  void invalidFieldsAreRefusedNextToTheField_data() {
    QTest::addColumn<int>("edit");
    QTest::addColumn<QString>("field");
    QTest::addColumn<bool>("eventField");
    QTest::newRow("magnitude 0 N") << int(Edit::kZeroMagnitude) << "magnitude_n" << true;
    QTest::newRow("no segment") << int(Edit::kNoSegment) << "segment" << true;
    QTest::newRow("gait phase 1.0") << int(Edit::kPhaseOne) << "trigger_value" << true;
    QTest::newRow("zero direction") << int(Edit::kZeroDirection) << "direction" << true;
    QTest::newRow("random magnitude upper end below lower") << int(Edit::kMagnitudeMaxBelow) << "magnitude_max_n" << true;
    QTest::newRow("random time upper end below lower") << int(Edit::kTimeMaxBelow) << "trigger_value_max" << true;
    QTest::newRow("push of 0 s") << int(Edit::kPushWithoutDuration) << "duration_s" << true;
    QTest::newRow("no name") << int(Edit::kEmptyName) << "name" << false;
  }
  void invalidFieldsAreRefusedNextToTheField() {
    QFETCH(int, edit);
    QFETCH(QString, field);
    QFETCH(bool, eventField);
    test::UiFixture f;
    ui::ProtocolEditor editor(*f.context);
    editor.show();
    QVERIFY(QTest::qWaitForWindowExposed(&editor));
    typeValidProtocol(editor);
    apply(editor, static_cast<Edit>(edit));
    if (eventField) {
      // shown while typing, before Save
      QVERIFY2(!editor.eventForm()->messages().message(field).isEmpty(),
               qPrintable(QStringLiteral("no live message next to ") + field));
    }
    QTest::mouseClick(child<QPushButton>(editor, "saveProtocol"), Qt::LeftButton);
    const QString message = eventField ? editor.eventForm()->messages().message(field)
                                       : editor.messages().message(field);
    QVERIFY2(!message.isEmpty(), qPrintable(QStringLiteral("no message next to ") + field));
    auto* label = editor.findChild<QLabel*>(QStringLiteral("message_") + field);
    QVERIFY(label && label->isVisible());
    QVERIFY(ProtocolRepository(*f.db).List().empty());
  }

  void validProtocolIsStoredAsJsonAndRows() {
    test::UiFixture f;
    ui::ProtocolEditor editor(*f.context);
    editor.show();
    typeValidProtocol(editor);
    // a second event: duplicate, then make it a joint-angle push at the left shank
    QTest::mouseClick(child<QPushButton>(editor, "duplicateEvent"), Qt::LeftButton);
    choose(child<QComboBox>(editor, "eventKind"), QStringLiteral("push"));
    choose(child<QComboBox>(editor, "eventTrigger"), QStringLiteral("joint_angle"));
    choose(child<QComboBox>(editor, "eventJoint"), QStringLiteral("left_knee"));
    retype(child<QDoubleSpinBox>(editor, "eventTriggerValue"), QStringLiteral("30"));  // degrees
    QTest::mouseClick(child<QCheckBox>(editor, "eventSegment_right_thigh"), Qt::LeftButton);
    QTest::mouseClick(child<QCheckBox>(editor, "eventSegment_left_shank"), Qt::LeftButton);
    retype(child<QDoubleSpinBox>(editor, "eventDuration"), QStringLiteral("0.3"));
    QSignalSpy saved(&editor, &ui::ProtocolEditor::saved);
    QTest::mouseClick(child<QPushButton>(editor, "saveProtocol"), Qt::LeftButton);
    QCOMPARE(saved.count(), 1);
    const auto stored = ProtocolRepository(*f.db).FindByName("Thigh push at 2 s");
    QVERIFY(stored.has_value());
    QCOMPARE(stored->events.size(), std::size_t{2});
    const Protocol p = Protocol::FromJson(stored->json);
    QCOMPARE(p.events.size(), std::size_t{2});
    QCOMPARE(p.events[0].kind, PerturbationKind::kInteraction);
    QCOMPARE(p.events[1].kind, PerturbationKind::kPush);
    QCOMPARE(p.events[1].trigger, TriggerType::kJointAngle);
    QCOMPARE(p.events[1].joint, ExoJoint::kLeftKnee);
    QVERIFY(std::abs(p.events[1].flexion_rad - 30 * M_PI / 180) < 1e-3);
    QCOMPARE(p.events[1].segments.size(), std::size_t{1});
    QCOMPARE(p.events[1].segments[0], Segment::kLeftShank);
    QCOMPARE(p.events[1].duration_s, 0.3);
    QCOMPARE(stored->events[1].trigger_joint, std::string("left_knee"));
  }

  void duplicateNameIsRefused() {
    test::UiFixture f;
    ui::ProtocolEditor editor(*f.context);
    typeValidProtocol(editor);
    QVERIFY(editor.save().has_value());
    typeValidProtocol(editor);  // a new protocol with the same name
    QVERIFY(!editor.save().has_value());
    QVERIFY(!editor.messages().message(QStringLiteral("name")).isEmpty() || !editor.generalMessage().isEmpty());
    QCOMPARE(ProtocolRepository(*f.db).List().size(), std::size_t{1});
  }
};

QTEST_MAIN(ProtocolEditorTest)
#include "protocol_editor_test.moc"
