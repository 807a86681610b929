#pragma once
// The trial comparison as a PDF (issue "Trial reports"), drawn with QPainter onto QPdfWriter:
//   1. summary: sources, the Table 11 layout (support-domain proportions, mean ± sd), the paper's
//      Table 11 for reference, per-controller and per-trial overviews;
//   2. physiology and compliance: DTW (whole session and span, windows stated), tracking error,
//      force response (peak, time to < 10 N, impulse);
//   3. hip and knee flexion against the reference, one trial per controller;
//   4. interaction force |F| with the 180 N safety threshold and the 10 N f_min, whole trial and
//      aligned on the first perturbation (Figure 14);
//   5. ZMP seen from above (x-y) with the support-polygon centre, and the ZMP relative to the
//      centre;
//   6. the support-domain gauge over time (Table 11's levels as lines).

#include <QColor>
#include <QString>
#include <string>

#include "ui/report/report_csv.h"
#include "ui/report/trial_comparison.h"

namespace exo::report {

/// Writes the PDF to `path`. Needs a QGuiApplication (offscreen platform without a display);
/// call from its thread. Throws std::runtime_error when the file cannot be written.
void writeComparisonPdf(const TrialComparison& c, const ReportInfo& info, const QString& path);

/// Pen colour of a controller in every plot (position blue, admittance orange, bdmg green,
/// optimal red, others from a fixed palette by `index`).
QColor controllerColour(const std::string& controller, int index);

}  // namespace exo::report
