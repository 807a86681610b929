#include "ui/report/report_pdf.h"

#include "core/control/balance_flag.h"

#include <QCoreApplication>
#include <QFontMetricsF>
#include <QPageLayout>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "core/gait/joints.h"
#include "core/metrics/clinical_limits.h"
#include "core/geometry/sole_support.h"
#include "ui/report/plot_painter.h"

namespace exo::report {
namespace {

// the paper's Table 11 (hardware, Test 2, from foot pressure), % of ZMP samples per support-domain
// level
struct PaperColumn {
  const char* controller;
  double pct[5];
};
constexpr PaperColumn kPaperTable11[] = {{"position", {30.2, 62.2, 68.5, 80.2, 89.2}},
                                         {"admittance", {18.4, 28.1, 53.3, 73.4, 82.9}},
                                         {"optimal", {25.4, 58.2, 75, 89.9, 96.7}}};

QString Q(const std::string& s) { return QString::fromStdString(s); }

QString Fmt(const Stat& s, int decimals) {
  if (s.n == 0 || !std::isfinite(s.mean)) return QStringLiteral("–");
  QString t = QString::number(s.mean, 'f', decimals);
  if (s.n > 1 && std::isfinite(s.sd)) t += QStringLiteral(" ± ") + QString::number(s.sd, 'f', decimals);
  return t;
}

QString JointTitle(std::size_t e) {
  static const char* names[] = {
      QT_TRANSLATE_NOOP("ReportPdf", "Right hip"), QT_TRANSLATE_NOOP("ReportPdf", "Left hip"),
      QT_TRANSLATE_NOOP("ReportPdf", "Right knee"), QT_TRANSLATE_NOOP("ReportPdf", "Left knee")};
  return QCoreApplication::translate("ReportPdf", names[e]);
}

// page cursor: headings, wrapped text and tables flow down the page
class Page {
 public:
  Page(QPainter& p, double w, double h) : p_(p), w_(w), h_(h) {}
  double width() const { return w_; }
  double height() const { return h_; }
  double y() const { return y_; }
  void skip(double dy) { y_ += dy; }
  void reset() { y_ = 0; }
  void heading(const QString& text, double scale = 1.25) {
    QFont f = p_.font();
    QFont big = f;
    big.setBold(true);
    big.setPointSizeF(f.pointSizeF() * scale);
    p_.setFont(big);
    const double h = QFontMetricsF(big).height();
    p_.setPen(Qt::black);
    p_.drawText(QRectF(0, y_, w_, h), Qt::AlignLeft | Qt::AlignVCenter, text);
    p_.setFont(f);
    y_ += h * 1.3;
  }
  void text(const QString& t, QColor colour = Qt::black) {
    const QRectF box = p_.boundingRect(QRectF(0, y_, w_, h_), Qt::TextWordWrap, t);
    p_.setPen(colour);
    p_.drawText(QRectF(0, y_, w_, box.height()), Qt::TextWordWrap, t);
    y_ += box.height() + 3;
  }
  void table(const std::vector<double>& widths, const QStringList& header,
             const std::vector<QStringList>& rows) {
    y_ += drawTable(p_, QPointF(0, y_), widths, header, rows) + 10;
  }

 private:
  QPainter& p_;
  double w_, h_, y_ = 0;
};

std::vector<double> Columns(double first, double rest, std::size_t n) {
  std::vector<double> w{first};
  for (std::size_t i = 0; i < n; ++i) w.push_back(rest);
  return w;
}

QStringList ControllerHeader(const TrialComparison& c, const QString& first) {
  QStringList h{first};
  for (const ControllerSummary& s : c.controllers) h << Q(s.controller);
  return h;
}

void SummaryPage(Page& pg, const TrialComparison& c, const ReportInfo& info) {
  pg.heading(Q(info.title), 1.6);
  std::set<std::string> patients, protocols;
  const std::string none = QCoreApplication::translate("ReportPdf", "(none)").toStdString();
  for (const TrialResult& t : c.trials) {
    patients.insert(t.patient.empty() ? none : t.patient);
    protocols.insert(t.protocol.empty() ? none : t.protocol);
  }
  auto join = [](const std::set<std::string>& s) {
    QStringList l;
    for (const auto& x : s) l << Q(x);
    return l.join(", ");
  };
  pg.text(QCoreApplication::translate("ReportPdf", "Database: %1    Generated: %2")
              .arg(Q(info.database), Q(info.generated_at)));
  pg.text(
      QCoreApplication::translate("ReportPdf", "Patient(s): %1    Protocol(s): %2    Trials: %3")
          .arg(join(patients), join(protocols))
          .arg(c.trials.size()));
  QStringList per;
  for (const ControllerSummary& s : c.controllers) {
    QStringList ids;
    for (int64_t id : s.sessions) ids << QString::number(id);
    per << QCoreApplication::translate("ReportPdf", "%1: sessions %2")
               .arg(Q(s.controller), ids.join(", "));
  }
  pg.text(per.join(QStringLiteral("; ")));
  int falls = 0;
  double fall_time = 0;
  for (const TrialResult& t : c.trials) {
    if (t.fell) {
      ++falls;
      fall_time += t.metrics.duration_s;
    }
  }
  if (falls > 0) {
    pg.text(QCoreApplication::translate(
                "ReportPdf",
                "%1 of %2 trials ended with a fall (after %3 s on average); their "
                "metrics cover the samples up to the fall.")
                .arg(falls)
                .arg(c.trials.size())
                .arg(fall_time / falls, 0, 'f', 2),
            QColor(160, 0, 0));
  }
  pg.skip(6);

  const std::size_t n = c.controllers.size();
  pg.heading(QCoreApplication::translate(
                 "ReportPdf",
                 "Balance (Table 11): ZMP from foot pressure (CoP) in the support domain, %"),
             1.05);
  std::vector<QStringList> rows;
  for (std::size_t k = 0; k < kSupportLevels.size(); ++k) {
    QStringList r{
        QCoreApplication::translate("ReportPdf", "%1 % support domain").arg(kSupportLevels[k])};
    for (const ControllerSummary& s : c.controllers) r << Fmt(s.support_pct[k], 1);
    rows.push_back(r);
  }
  pg.table(Columns(170, std::min(130.0, (pg.width() - 170) / std::max<std::size_t>(n, 1)), n),
           ControllerHeader(c, QCoreApplication::translate("ReportPdf", "Support domain")), rows);
  pg.text(QCoreApplication::translate(
              "ReportPdf",
              "Mean ± sample sd over trials. A sample counts in the k % domain when the centre "
              "of pressure of the sole pressure lies inside the hull of the loaded soles (each "
              "carrying at least %1 % of the load on both) scaled by k/100 about its centroid; "
              "samples without a loaded sole count as outside. Trials recorded before foot "
              "pressure was stored are left out (–).")
              .arg(100 * kSoleLoadShare, 0, 'f', 0),
          QColor(70, 70, 70));
  rows.clear();
  for (std::size_t k = 0; k < kSupportLevels.size(); ++k) {
    QStringList r{
        QCoreApplication::translate("ReportPdf", "%1 % support polygon").arg(kSupportLevels[k])};
    for (const ControllerSummary& s : c.controllers) r << Fmt(s.cart_table_support_pct[k], 1);
    rows.push_back(r);
  }
  pg.heading(QCoreApplication::translate(
                 "ReportPdf", "Cart-table ZMP in the contact polygon (a balance channel, not Table 11), %"),
             1.0);
  pg.table(Columns(170, std::min(130.0, (pg.width() - 170) / std::max<std::size_t>(n, 1)), n),
           ControllerHeader(c, QCoreApplication::translate("ReportPdf", "Support polygon")), rows);
  pg.text(QCoreApplication::translate(
              "ReportPdf",
              "The cart-table ZMP (centre of mass and its acceleration) inside the hull of the "
              "loaded ground contacts scaled by k/100 about its centroid."),
          QColor(70, 70, 70));
  rows.clear();
  for (std::size_t k = 0; k < kSupportLevels.size(); ++k) {
    QStringList r{
        QCoreApplication::translate("ReportPdf", "%1 % support domain").arg(kSupportLevels[k])};
    for (const PaperColumn& col : kPaperTable11) r << QString::number(col.pct[k], 'f', 1);
    rows.push_back(r);
  }
  pg.heading(QCoreApplication::translate(
                 "ReportPdf", "For reference: the paper's Table 11 (hardware, Test 2, %)"),
             1.0);
  pg.table({170, 110, 110, 110},
           {QCoreApplication::translate("ReportPdf", "Support domain"), QStringLiteral("position"),
            QStringLiteral("admittance"), QStringLiteral("optimal")},
           rows);

  pg.heading(QCoreApplication::translate("ReportPdf", "Sessions per controller"), 1.05);
  rows.clear();
  auto add = [&](const QString& label, auto get) {
    QStringList r{label};
    for (const ControllerSummary& s : c.controllers) r << get(s);
    rows.push_back(r);
  };
  add(QCoreApplication::translate("ReportPdf", "trials (falls)"), [](const ControllerSummary& s) {
    return QStringLiteral("%1 (%2)").arg(s.sessions.size()).arg(s.falls);
  });
  add(QCoreApplication::translate("ReportPdf", "duration, s"),
      [](const ControllerSummary& s) { return Fmt(s.duration_s, 2); });
  add(QCoreApplication::translate("ReportPdf", "distance, m"),
      [](const ControllerSummary& s) { return Fmt(s.distance_m, 2); });
  add(QCoreApplication::translate("ReportPdf", "time with b = 0, %"),
      [](const ControllerSummary& s) { return Fmt(s.imbalance_pct, 1); });
  add(QCoreApplication::translate("ReportPdf", "peak |F| of the trial, N"),
      [](const ControllerSummary& s) { return Fmt(s.session_peak_force_n, 1); });
  add(QCoreApplication::translate("ReportPdf", "time with |F| above the safety threshold, s"),
      [](const ControllerSummary& s) { return Fmt(s.session_above_threshold_s, 2); });
  pg.table(Columns(170, std::min(130.0, (pg.width() - 170) / std::max<std::size_t>(n, 1)), n),
           ControllerHeader(c, QString()), rows);
  pg.text(QCoreApplication::translate(
              "ReportPdf",
              "b = 0 (out of balance): no foot carries load, or the extrapolated centre of mass "
              "lies beyond one recovery step (%1 m reach, %2 s swing) of the support polygon.")
              .arg(CaptureConfig{}.step_reach_m, 0, 'f', 2)
              .arg(CaptureConfig{}.step_time_s, 0, 'f', 2),
          QColor(70, 70, 70));

  pg.heading(QCoreApplication::translate("ReportPdf", "Trials"), 1.05);
  rows.clear();
  for (const TrialResult& t : c.trials) {
    const SessionMetrics& m = t.metrics;
    rows.push_back(
        {QString::number(t.session_id), Q(t.controller), Q(t.protocol),
         QString::number(t.body_weight_support_pct, 'f', 0), QString::number(t.seed),
         Q(t.status),
         QString::number(m.duration_s, 'f', 2), QString::number(m.support_pct[4], 'f', 1),
         QString::number(m.peak_force_n, 'f', 1)});
    if (pg.y() > pg.height() - 40) break;
  }
  pg.table({55, 80, 90, 50, 60, 130, 65, 70, 70},
           {QCoreApplication::translate("ReportPdf", "session"),
            QCoreApplication::translate("ReportPdf", "controller"),
            QCoreApplication::translate("ReportPdf", "protocol"),
            QCoreApplication::translate("ReportPdf", "BWS %"),
            QCoreApplication::translate("ReportPdf", "seed"),
            QCoreApplication::translate("ReportPdf", "status"),
            QCoreApplication::translate("ReportPdf", "length s"),
            QCoreApplication::translate("ReportPdf", "CoP in 100 %"),
            QCoreApplication::translate("ReportPdf", "peak N")},
           rows);
}

void MetricsPage(Page& pg, const TrialComparison& c) {
  const std::size_t n = c.controllers.size();
  const std::vector<double> widths =
      Columns(190, std::min(130.0, (pg.width() - 190) / std::max<std::size_t>(n, 1)), n);
  pg.heading(QCoreApplication::translate(
                 "ReportPdf", "Physiological performance: DTW of q against the reference (rad)"),
             1.05);
  // one sentence for the translator; the window description is shared with the CSV (data)
  pg.text(QCoreApplication::translate(
              "ReportPdf",
              "Windows: %1. The distance grows with the number of samples: compare trials of "
              "equal length, or the per-sample values. Trials that ended before the "
              "span's end are left out of the span DTW (n says how many count).")
              .arg(Q(dtwWindowText(c))),
          QColor(70, 70, 70));
  auto joint_rows = [&](auto get, int decimals) {
    std::vector<QStringList> rows;
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      QStringList r{JointTitle(e)};
      for (const ControllerSummary& s : c.controllers) {
        const Stat st = get(s, e);
        r << Fmt(st, decimals) +
                 (st.n != static_cast<int>(s.sessions.size())
                      ? QCoreApplication::translate("ReportPdf", " (n=%1)").arg(st.n)
                      : QString());
      }
      rows.push_back(r);
    }
    return rows;
  };
  if (c.options.dtw_span) {
    pg.heading(QCoreApplication::translate(
                   "ReportPdf",
                   "DTW over %1–%2 s (paper, left hip: position 0.6148, optimal 3.26895, "
                   "admittance 6.197)")
                   .arg(c.options.dtw_span->t0_s)
                   .arg(c.options.dtw_span->t1_s),
               0.95);
    pg.table(
        widths, ControllerHeader(c, QCoreApplication::translate("ReportPdf", "Joint")),
        joint_rows([](const ControllerSummary& s, std::size_t e) { return s.dtw_span_rad[e]; }, 3));
  }
  pg.heading(QCoreApplication::translate("ReportPdf", "DTW over the whole session"), 0.95);
  pg.table(widths, ControllerHeader(c, QCoreApplication::translate("ReportPdf", "Joint")),
           joint_rows([](const ControllerSummary& s, std::size_t e) { return s.dtw_rad[e]; }, 2));
  pg.heading(QCoreApplication::translate("ReportPdf", "DTW over the whole session per sample"),
             0.95);
  pg.table(
      widths, ControllerHeader(c, QCoreApplication::translate("ReportPdf", "Joint")),
      joint_rows([](const ControllerSummary& s, std::size_t e) { return s.dtw_per_sample_rad[e]; },
                 4));
  pg.heading(QCoreApplication::translate(
                 "ReportPdf",
                 "Tracking error: mean |q − q̂| (rad; paper: right hip 0.0995, left hip "
                 "0.106, right knee 0.1552, left knee 0.1506)"),
             0.95);
  pg.table(
      widths, ControllerHeader(c, QCoreApplication::translate("ReportPdf", "Joint")),
      joint_rows([](const ControllerSummary& s, std::size_t e) { return s.tracking_error_rad[e]; },
                 4));

  pg.heading(QCoreApplication::translate("ReportPdf",
                                         "Compliance: force response after each perturbation"),
             1.05);
  std::vector<QStringList> rows;
  auto add = [&](const QString& label, auto get) {
    QStringList r{label};
    for (const ControllerSummary& s : c.controllers) r << get(s);
    rows.push_back(r);
  };
  add(QCoreApplication::translate("ReportPdf", "episodes (settled)"),
      [](const ControllerSummary& s) {
        return QStringLiteral("%1 (%2)").arg(s.episodes).arg(s.settled_episodes);
      });
  add(QCoreApplication::translate("ReportPdf", "peak |F|, N"),
      [](const ControllerSummary& s) { return Fmt(s.response_peak_n, 1); });
  add(QCoreApplication::translate("ReportPdf", "time to |F| < %1 N, s")
          .arg(c.options.force.threshold_n),
      [](const ControllerSummary& s) { return Fmt(s.response_settle_s, 2); });
  add(QCoreApplication::translate("ReportPdf", "impulse ∫|F| dt, N s"),
      [](const ControllerSummary& s) { return Fmt(s.response_impulse_ns, 1); });
  pg.table(widths, ControllerHeader(c, QString()), rows);
  pg.text(QCoreApplication::translate(
              "ReportPdf",
              "Pooled over every perturbation episode of the controller's trials. An "
              "episode starts with the perturbation and settles when no perturbation "
              "acts and |F| < %1 N; episodes cut by a fall or the session end are "
              "unsettled and have no settle time.")
              .arg(c.options.force.threshold_n),
          QColor(70, 70, 70));
}

template <typename F>
PlotSeries Series(const TrialResult& t, const QString& label, const QColor& colour, F y) {
  PlotSeries s;
  s.label = label;
  s.colour = colour;
  s.points.reserve(t.samples.size());
  for (const Sample& x : t.samples) s.points.emplace_back(x.time_s, y(x));
  return s;
}

QString TrialLabel(const TrialResult& t) {
  return QCoreApplication::translate("ReportPdf", "%1 (session %2%3)")
      .arg(Q(t.controller))
      .arg(t.session_id)
      .arg(t.fell ? QCoreApplication::translate("ReportPdf", ", fell") : QString());
}

void AnglesPage(QPainter& p, Page& pg, const TrialComparison& c) {
  pg.heading(
      QCoreApplication::translate(
          "ReportPdf", "Hip and knee flexion against the reference (one trial per controller)"),
      1.05);
  const double top = pg.y(), w = pg.width() / 2, h = (pg.height() - top) / 2;
  const TrialResult* first = c.plotTrial(c.controllers.front().controller);
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    const auto joint = static_cast<ExoJoint>(e);
    PlotSpec spec;
    spec.title = JointTitle(e);
    spec.x_label = QCoreApplication::translate("ReportPdf", "time, s");
    spec.y_label = QCoreApplication::translate("ReportPdf", "flexion, rad");
    PlotSeries ref =
        Series(*first, QCoreApplication::translate("ReportPdf", "reference"), Qt::black,
               [&](const Sample& x) { return ClinicalFlexion(joint, x.q_ref[e]); });
    ref.style = Qt::DashLine;
    spec.series.push_back(ref);
    for (std::size_t i = 0; i < c.controllers.size(); ++i) {
      const TrialResult* t = c.plotTrial(c.controllers[i].controller);
      spec.series.push_back(Series(*t, TrialLabel(*t), controllerColour(t->controller, static_cast<int>(i)),
                                   [&](const Sample& x) { return ClinicalFlexion(joint, x.q[e]); }));
    }
    const double x = (e % 2) * w, y = top + (e / 2) * h;
    drawPlot(p, QRectF(x, y, w - 6, h - 8), spec);
  }
}

void ForcePage(QPainter& p, Page& pg, const TrialComparison& c) {
  pg.heading(
      QCoreApplication::translate("ReportPdf", "Interaction force |F| (one trial per controller)"),
      1.05);
  const double top = pg.y(), h = (pg.height() - top) / 2;
  PlotSpec whole, aligned;
  whole.title = QCoreApplication::translate("ReportPdf", "Whole trial");
  aligned.title =
      QCoreApplication::translate("ReportPdf", "Aligned on the first perturbation (Figure 14)");
  whole.x_label = QCoreApplication::translate("ReportPdf", "time, s");
  aligned.x_label =
      QCoreApplication::translate("ReportPdf", "time since the perturbation started, s");
  whole.y_label = aligned.y_label = QCoreApplication::translate("ReportPdf", "|F|, N");
  const PlotLine safety{kForceSafetyThresholdN,
                        QCoreApplication::translate("ReportPdf", "safety threshold %1 N")
                            .arg(kForceSafetyThresholdN),
                        QColor(200, 0, 0), Qt::DashLine};
  const PlotLine fmin{
      c.options.force.threshold_n,
      QCoreApplication::translate("ReportPdf", "f_min %1 N").arg(c.options.force.threshold_n),
      QColor(90, 90, 90), Qt::DotLine};
  whole.lines = aligned.lines = {safety, fmin};
  double peak = 0;
  for (std::size_t i = 0; i < c.controllers.size(); ++i) {
    const TrialResult* t = c.plotTrial(c.controllers[i].controller);
    const QColor colour = controllerColour(t->controller, static_cast<int>(i));
    whole.series.push_back(Series(*t, TrialLabel(*t), colour, [](const Sample& x) { return x.force_n; }));
    double start = NAN;
    for (const Sample& x : t->samples) {
      if (x.flags & kSamplePerturbed) {
        start = x.time_s;
        break;
      }
    }
    PlotSeries s;
    s.label = TrialLabel(*t);
    s.colour = colour;
    for (const Sample& x : t->samples) {
      peak = std::max(peak, x.force_n);
      if (std::isfinite(start) && x.time_s >= start - 0.2 && x.time_s <= start + 3.0) {
        s.points.emplace_back(x.time_s - start, x.force_n);
      }
    }
    aligned.series.push_back(s);
  }
  bool any_perturbation = false;
  for (const PlotSeries& s : aligned.series) any_perturbation |= !s.points.empty();
  if (!any_perturbation) {
    aligned.title += QCoreApplication::translate(
        "ReportPdf", " — no perturbation acted before these trials ended");
  }
  // the whole trial on the safety threshold's scale; the aligned view scaled to the forces
  const double ymax = std::max(peak, 20.0) * 1.1;
  whole.range = QRectF(c.trials.front().samples.front().time_s, 0, 1, std::max(200.0, ymax));
  double t1 = 0;
  for (const TrialResult& t : c.trials) t1 = std::max(t1, t.samples.back().time_s);
  whole.range->setRight(std::max(t1, whole.range->left() + 0.1));
  aligned.range = QRectF(-0.2, 0, 3.2, peak > 150 ? std::max(200.0, ymax) : ymax);
  drawPlot(p, QRectF(0, top, pg.width(), h - 8), whole);
  drawPlot(p, QRectF(0, top + h, pg.width(), h - 8), aligned);
}

void ZmpPage(QPainter& p, Page& pg, const TrialComparison& c) {
  pg.heading(QCoreApplication::translate("ReportPdf",
                                         "Cart-table ZMP and the support-polygon centre, seen from above"),
             1.05);
  pg.text(QCoreApplication::translate(
              "ReportPdf",
              "Left: world x (forward) and y (left) of the cart-table ZMP (line) and of the "
              "support-polygon centroid (grey dots). Right: the ZMP relative to the "
              "centroid, equal scales; coloured when inside the polygon, grey "
              "outside."),
          QColor(70, 70, 70));
  const std::size_t n = c.controllers.size();
  const double top = pg.y(), h = (pg.height() - top) / static_cast<double>(std::max<std::size_t>(n, 2));
  for (std::size_t i = 0; i < n; ++i) {
    const TrialResult* t = c.plotTrial(c.controllers[i].controller);
    const QColor colour = controllerColour(t->controller, static_cast<int>(i));
    PlotSpec world, rel;
    world.title = TrialLabel(*t);
    world.x_label = QCoreApplication::translate("ReportPdf", "x, m");
    world.y_label = QCoreApplication::translate("ReportPdf", "y, m");
    PlotSeries centre, zmp, inside, outside;
    centre.label = QCoreApplication::translate("ReportPdf", "support centre");
    centre.colour = QColor(110, 110, 110);
    centre.dots = true;
    zmp.label = QCoreApplication::translate("ReportPdf", "cart-table ZMP");
    zmp.colour = colour;
    inside.label = QCoreApplication::translate("ReportPdf", "ZMP − centre, inside");
    inside.colour = colour;
    inside.dots = true;
    outside.label = QCoreApplication::translate("ReportPdf", "outside");
    outside.colour = QColor(170, 170, 170);
    outside.dots = true;
    for (const Sample& x : t->samples) {
      const bool contact = x.support_points > 0;
      if (contact) centre.points.emplace_back(x.support_centre[0], x.support_centre[1]);
      zmp.points.emplace_back(x.zmp[0], x.zmp[1]);
      if (!contact) continue;
      const QPointF d(x.zmp[0] - x.support_centre[0], x.zmp[1] - x.support_centre[1]);
      (x.zmp_inside() ? inside : outside).points.push_back(d);
    }
    world.series = {centre, zmp};
    rel.title = QCoreApplication::translate("ReportPdf", "cart-table ZMP relative to the centre");
    rel.x_label = QCoreApplication::translate("ReportPdf", "Δx, m");
    rel.y_label = QCoreApplication::translate("ReportPdf", "Δy, m");
    rel.series = {outside, inside};
    rel.equal_aspect = true;
    rel.range = QRectF(-0.3, -0.3, 0.6, 0.6);
    const double y = top + i * h;
    drawPlot(p, QRectF(0, y, pg.width() * 0.62, h - 6), world);
    drawPlot(p, QRectF(pg.width() * 0.62, y, pg.width() * 0.38, h - 6), rel);
  }
}

// the support-domain gauges (Table 11's CoP and the cart-table ZMP) and the balance state b over
// time, one trial per controller
void GaugeAndBalancePage(QPainter& p, Page& pg, const TrialComparison& c) {
  pg.heading(QCoreApplication::translate("ReportPdf", "Support-domain gauges and balance state over time"), 1.05);
  pg.text(QCoreApplication::translate(
              "ReportPdf",
              "The smallest k/100 whose scaled domain holds the point (≤ 1: inside; no "
              "support: off the scale). The dotted lines are Table 11's levels 0.2 … 1.0."),
          QColor(70, 70, 70));
  double t0 = INFINITY, t1 = -INFINITY;
  for (const ControllerSummary& s : c.controllers) {
    const TrialResult* t = c.plotTrial(s.controller);
    t0 = std::min(t0, t->samples.front().time_s);
    t1 = std::max(t1, t->samples.back().time_s);
  }
  const double h = std::min(pg.height() - pg.y(), pg.height() * 0.3);
  const auto gauge = [&](const QString& title, double Sample::*scale, double top) {
    PlotSpec spec;
    spec.title = title;
    spec.x_label = QCoreApplication::translate("ReportPdf", "time, s");
    spec.y_label = QCoreApplication::translate("ReportPdf", "gauge (k/100)");
    for (int k : kSupportLevels) {
      spec.lines.push_back({k / 100.0, QStringLiteral("%1 %").arg(k), QColor(120, 120, 120), Qt::DotLine});
    }
    for (std::size_t i = 0; i < c.controllers.size(); ++i) {
      const TrialResult* t = c.plotTrial(c.controllers[i].controller);
      spec.series.push_back(Series(*t, TrialLabel(*t), controllerColour(t->controller, static_cast<int>(i)),
                                   [scale](const Sample& x) {
                                     return std::isfinite(x.*scale) ? std::min(x.*scale, 2.5) : NAN;
                                   }));
    }
    spec.range = QRectF(t0, 0, std::max(t1 - t0, 0.1), 2.5);
    drawPlot(p, QRectF(0, top, pg.width(), h - 6), spec);
  };
  gauge(QCoreApplication::translate("ReportPdf",
                                    "Table 11: ZMP from foot pressure (CoP) in the loaded soles"),
        &Sample::cop_support_scale, pg.y());
  gauge(QCoreApplication::translate("ReportPdf", "Cart-table ZMP in the contact polygon"),
        &Sample::zmp_support_scale, pg.y() + h);

  // the balance state over time (the paper's Figures 9-10): one band per controller
  PlotSpec b;
  b.title = QCoreApplication::translate("ReportPdf", "Balance state b over time (Figures 9–10)");
  b.x_label = QCoreApplication::translate("ReportPdf", "time, s");
  b.y_label = QCoreApplication::translate("ReportPdf", "b (low 0, high 1), one band per controller");
  const std::size_t n = c.controllers.size();
  for (std::size_t i = 0; i < n; ++i) {
    const TrialResult* t = c.plotTrial(c.controllers[i].controller);
    const double band = 1.5 * static_cast<double>(n - 1 - i);
    b.series.push_back(Series(*t, TrialLabel(*t), controllerColour(t->controller, static_cast<int>(i)),
                              [band](const Sample& x) { return band + (x.balanced() ? 1.0 : 0.0); }));
  }
  b.range = QRectF(t0, -0.25, std::max(t1 - t0, 0.1), 1.5 * static_cast<double>(n));
  drawPlot(p, QRectF(0, pg.y() + 2 * h + 6, pg.width(), std::min(pg.height() - pg.y() - 2 * h - 6, pg.height() * 0.3)), b);
}

}  // namespace

QColor controllerColour(const std::string& controller, int index) {
  if (controller == "position") return QColor(31, 119, 180);
  if (controller == "admittance") return QColor(255, 127, 14);
  if (controller == "bdmg") return QColor(44, 160, 44);
  if (controller == "optimal") return QColor(214, 39, 40);
  static const QColor palette[] = {QColor(148, 103, 189), QColor(140, 86, 75), QColor(227, 119, 194),
                                   QColor(23, 190, 207), QColor(188, 189, 34)};
  return palette[index % 5];
}

void writeComparisonPdf(const TrialComparison& c, const ReportInfo& info, const QString& path) {
  if (c.trials.empty() || c.controllers.empty()) {
    throw std::runtime_error("the report has no trials to draw");
  }
  QPdfWriter writer(path);
  writer.setPageSize(QPageSize(QPageSize::A4));
  writer.setPageMargins(QMarginsF(14, 14, 14, 14), QPageLayout::Millimeter);
  writer.setResolution(100);
  writer.setTitle(Q(info.title));
  writer.setCreator(QStringLiteral("ExoBalance"));
  QPainter p;
  if (!p.begin(&writer)) {
    throw std::runtime_error("cannot write the PDF '" + path.toStdString() + "'");
  }
  p.setRenderHint(QPainter::Antialiasing);
  QFont font(QStringLiteral("DejaVu Sans"));
  font.setPointSizeF(7.5);
  p.setFont(font);
  Page pg(p, writer.width(), writer.height());
  SummaryPage(pg, c, info);
  auto next = [&] {
    writer.newPage();
    pg.reset();
  };
  next();
  MetricsPage(pg, c);
  next();
  AnglesPage(p, pg, c);
  next();
  ForcePage(p, pg, c);
  next();
  ZmpPage(p, pg, c);
  next();
  GaugeAndBalancePage(p, pg, c);
  if (!p.end()) throw std::runtime_error("writing the PDF '" + path.toStdString() + "' failed");
}

}  // namespace exo::report
