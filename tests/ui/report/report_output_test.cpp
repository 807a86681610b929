// The trial report's outputs: the CSV (header, Table 11 rows with mean/sd/n per controller, the
// other sections) and the PDF (a real file starting with %PDF, six pages, from QPdfWriter), whose
// visible text goes through the "ReportPdf" translation context.
#include <QFile>
#include <QGuiApplication>
#include <QSet>
#include <QTemporaryDir>
#include <QTranslator>
#include <QtTest>

#include "tests/ui/report/report_samples.h"
#include "ui/report/report_csv.h"
#include "ui/report/report_pdf.h"

using exo::test::SyntheticTrial;

namespace {

exo::report::TrialComparison Example() {
  std::vector<exo::report::TrialInput> in;
  in.push_back(SyntheticTrial(1, "position", 60, 10, 20, 0.1));
  in.push_back(SyntheticTrial(2, "position", 60, 20, 10, 0.2));
  in.push_back(SyntheticTrial(3, "admittance", 60, 5, 5, 0.3, true));
  exo::MetricsOptions options;
  options.dtw_span = exo::TimeSpan{0.2, 0.8};
  return exo::report::compareTrials(std::move(in), options);
}

// answers every "ReportPdf" look-up with a marked text and records what was asked
class RecordingTranslator : public QTranslator {
 public:
  bool isEmpty() const override { return false; }
  QString translate(const char* context, const char* source, const char* = nullptr,
                    int = -1) const override {
    if (qstrcmp(context, "ReportPdf") != 0) return QString();
    asked.insert(QString::fromUtf8(source));
    return QStringLiteral("[tr] ") + QString::fromUtf8(source);
  }
  mutable QSet<QString> asked;
};

}  // namespace

class ReportOutputTest : public QObject {
  Q_OBJECT

 private slots:
  void csvHasTheTable11Rows() {
    exo::report::ReportInfo info;
    info.database = "clinic.db";
    const QString csv = QString::fromStdString(exo::report::comparisonCsv(Example(), info));
    const QStringList lines = csv.split('\n', Qt::SkipEmptyParts);
    QVERIFY(lines[0].startsWith("# "));
    QVERIFY(csv.contains("# database: clinic.db"));
    QVERIFY(csv.contains("Sakoe-Chiba band 1 s"));
    QString header;
    for (const QString& l : lines) {
      if (l.startsWith("section,")) header = l;
    }
    QCOMPARE(header, QString("section,metric,unit,position mean,position sd,position n,"
                             "admittance mean,admittance sd,admittance n"));
    // position: 10/60 and 20/60 of the samples in the 20 % domain
    const QString row20 = lines.filter("table11,support_domain_20,").value(0);
    const QStringList f = row20.split(',');
    QCOMPARE(f.size(), 9);
    QVERIFY(std::abs(f[3].toDouble() - 25.0) < 1e-3);
    QVERIFY(std::abs(f[4].toDouble() - std::sqrt(2 * std::pow(100.0 / 12, 2))) < 1e-3);
    QCOMPARE(f[5], QString("2"));
    QCOMPARE(f[8], QString("1"));
    QCOMPARE(f[7], QString());  // one trial: no sd
    for (int k : {40, 60, 80, 100}) {
      QCOMPARE(lines.filter(QString("table11,support_domain_%1,%,").arg(k)).size(), 1);
    }
    // the cart-table ZMP's shares are their own section: position's first 10 / 20 of 60
    // samples lie in its 100 % polygon (report_samples.h), none in the 20 %
    for (int k : {20, 40, 60, 80, 100}) {
      QCOMPARE(lines.filter(QString("cart_table_zmp,support_polygon_%1,%,").arg(k)).size(), 1);
    }
    const QStringList ct = lines.filter("cart_table_zmp,support_polygon_100,").value(0).split(',');
    QVERIFY2(std::abs(ct.value(3).toDouble() - 25.0) < 1e-3, qPrintable(ct.join(',')));
    QCOMPARE(lines.filter("cart_table_zmp,support_polygon_20,").value(0).split(',').value(3).toDouble(), 0.0);
    for (const char* section : {"dtw_session,left_hip,rad,", "dtw_session_per_sample,right_knee,rad,",
                                "dtw_span_0.2_0.8s,left_hip,rad,", "tracking_error,left_knee,rad,",
                                "force_response,peak,N,", "force_response,time_to_below_10N,s,",
                                "force_response,impulse,N s,", "session,falls,count,"}) {
      QVERIFY2(lines.filter(section).size() == 1, section);
    }
    const QStringList falls = lines.filter("session,falls,count,").value(0).split(',');
    QCOMPARE(falls[3], QString("0"));
    QCOMPARE(falls[6], QString("1"));
  }

  void pdfIsWritten() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString path = dir.filePath("report.pdf");
    exo::report::ReportInfo info;
    info.database = "clinic.db";
    info.generated_at = "2026-01-01T00:00:00Z";
    exo::report::writeComparisonPdf(Example(), info, path);
    QFile f(path);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QByteArray pdf = f.readAll();
    QVERIFY(pdf.startsWith("%PDF-"));
    QVERIFY2(pdf.size() > 20000, qPrintable(QString::number(pdf.size())));
    QCOMPARE(pdf.count("/Type /Page\n") + pdf.count("/Type /Page\r") + pdf.count("/Type /Page "),
             qsizetype(6));
  }

  void pdfTextIsTranslatable() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    RecordingTranslator translator;
    QVERIFY(QCoreApplication::installTranslator(&translator));
    exo::report::ReportInfo info;
    exo::report::writeComparisonPdf(Example(), info, dir.filePath("report.pdf"));
    QCoreApplication::removeTranslator(&translator);
    // headings, table headers, the joint table (QT_TRANSLATE_NOOP), plot titles, axes, legends
    for (const char* s : {"Trials", "Support domain", "Joint", "Right hip", "Left knee",
                          "%1 % support domain", "Whole trial", "time, s", "|F|, N", "reference",
                          "%1 (session %2%3)", "Support-domain gauges and balance state over time",
                          "Table 11: ZMP from foot pressure (CoP) in the loaded soles",
                          "Cart-table ZMP in the contact polygon",
                          "Balance state b over time (Figures 9–10)"}) {
      QVERIFY2(translator.asked.contains(QString::fromUtf8(s)), s);
    }
    // controller names are data, not text
    QVERIFY(!translator.asked.contains("position"));
    QVERIFY(!translator.asked.contains("admittance"));
  }

  void pdfRefusesAnUnwritablePath() {
    exo::report::ReportInfo info;
    QVERIFY_THROWS_EXCEPTION(std::runtime_error,
                             exo::report::writeComparisonPdf(Example(), info, "/nonexistent/dir/r.pdf"));
  }

  void coloursAreStable() {
    QCOMPARE(exo::report::controllerColour("position", 5), QColor(31, 119, 180));
    QVERIFY(exo::report::controllerColour("x", 0) != exo::report::controllerColour("x", 1));
  }
};

QTEST_MAIN(ReportOutputTest)
#include "report_output_test.moc"
