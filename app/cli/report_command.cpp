// exobalance-cli report --db FILE --sessions 1,2,3 [--span 0.6:3.5 | --span none]
//     [--pdf OUT.pdf] [--csv OUT.csv] [--title TEXT]
// The comparison of the chosen sessions grouped by controller (ui/report): Table 11 layout,
// DTW, tracking error, force response; as PDF with plots and as CSV (at least one of them).
// exobalance-cli report progress --db FILE --patient CODE [--pdf OUT.pdf] [--csv OUT.csv]
// The patient's progress (ui/report/patient_progress.h): each session's stored figures by date,
// as trend plots (PDF) and a table (CSV); without files, the table on stdout.
// Files are written under a temporary name and renamed at the end: an error leaves none.

#include <QGuiApplication>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "app/cli/clinic_commands.h"
#include "app/cli/clinic_support.h"
#include "ui/report/patient_progress.h"
#include "ui/report/report_csv.h"
#include "ui/report/report_pdf.h"
#include "ui/report/trial_loader.h"

namespace exo::cli {
namespace {

std::optional<TimeSpan> ParseSpan(const std::string& text) {
  if (text == "none") return std::nullopt;
  const std::size_t colon = text.find(':');
  auto bad = [&] {
    return UsageError("--span expects T0:T1 in seconds with 0 <= T0 < T1 (or 'none'), got '" +
                      text + "'");
  };
  if (colon == std::string::npos) throw bad();
  char* end = nullptr;
  const std::string a = text.substr(0, colon), b = text.substr(colon + 1);
  const double t0 = std::strtod(a.c_str(), &end);
  if (a.empty() || *end != '\0') throw bad();
  const double t1 = std::strtod(b.c_str(), &end);
  if (b.empty() || *end != '\0') throw bad();
  if (!(t0 >= 0 && t1 > t0 && std::isfinite(t1))) throw bad();
  return TimeSpan{t0, t1};
}

void CheckOutput(const std::string& option, const std::string& path) {
  std::error_code ec;
  const std::filesystem::path p(path);
  if (!p.parent_path().empty() && !std::filesystem::is_directory(p.parent_path(), ec)) {
    throw UsageError("--" + option + ": directory '" + p.parent_path().string() +
                     "' does not exist");
  }
  if (std::filesystem::is_directory(p, ec)) {
    throw UsageError("--" + option + " '" + path + "' is a directory");
  }
}

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::ostringstream s;
  s << std::put_time(&tm, "%Y-%m-%dT%H:%M:%SZ");
  return s.str();
}

// QPdfWriter needs a QGuiApplication; without a display the offscreen platform serves
std::unique_ptr<QGuiApplication> MakeGuiApplication() {
  if (QGuiApplication::instance() != nullptr) return nullptr;
  if (std::getenv("QT_QPA_PLATFORM") == nullptr && std::getenv("DISPLAY") == nullptr &&
      std::getenv("WAYLAND_DISPLAY") == nullptr) {
    setenv("QT_QPA_PLATFORM", "offscreen", 1);
  }
  static int argc = 1;
  static char name[] = "exobalance-cli";
  static char* argv[] = {name, nullptr};
  return std::make_unique<QGuiApplication>(argc, argv);
}

// writes each (path, content writer) under "<path>.part", then renames them all; none on error
using FileWriters = std::vector<std::pair<std::string, std::function<void(const std::string&)>>>;
void WriteAll(const FileWriters& files) {
  std::vector<std::filesystem::path> parts;
  try {
    for (const auto& [path, write] : files) {
      parts.emplace_back(path + ".part");
      write(parts.back().string());
    }
  } catch (...) {
    std::error_code ec;
    for (const auto& p : parts) std::filesystem::remove(p, ec);
    throw;
  }
  for (const auto& [path, write] : files) std::filesystem::rename(path + ".part", path);
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

int Progress(const std::vector<std::string>& argv) {
  const Args args(argv, {"db", "patient", "pdf", "csv"}, {});
  if (!args.Has("patient")) throw UsageError("--patient CODE is required");
  const auto pdf = args.Optional("pdf");
  const auto csv = args.Optional("csv");
  if (pdf) CheckOutput("pdf", *pdf);
  if (csv) CheckOutput("csv", *csv);
  if (pdf && csv && std::filesystem::path(*pdf) == std::filesystem::path(*csv)) {
    throw UsageError("--pdf and --csv name the same file");
  }
  auto db = OpenDatabase(args, /*may_create=*/false);
  const Patient patient = RequirePatient(*db, args.String("patient", ""));
  const report::PatientProgress progress = report::loadPatientProgress(*db, patient.id);
  if (progress.points.empty() && (pdf || csv)) {
    throw UsageError("patient " + patient.code + " has no session with stored metrics yet");
  }
  FileWriters files;
  if (csv) {
    files.emplace_back(*csv, [&](const std::string& part) {
      WriteText(part, report::progressCsv(progress));
    });
  }
  std::unique_ptr<QGuiApplication> app;
  if (pdf) {
    app = MakeGuiApplication();
    files.emplace_back(*pdf, [&](const std::string& part) {
      report::writeProgressPdf(progress, QString::fromStdString(part));
    });
  }
  WriteAll(files);

  const auto& measures = report::progressMeasures();
  std::cout << "progress of " << patient.code << ": " << progress.points.size() << " sessions";
  if (pdf) std::cout << " -> " << *pdf;
  if (csv) std::cout << " -> " << *csv;
  std::cout << "\n" << std::left << std::setw(7) << "id" << std::setw(18) << "date" << std::setw(11)
            << "controller" << std::setw(10) << "status";
  const std::size_t shown[] = {0, 1, 2, 4, 6, 7, 8, 10};  // 100 %, 40 %, DTW hip/knee, force...
  const char* heads[] = {"100%", "40%", "dtwRhip", "dtwRknee", "peakN", "t<10N", "dist_m", "falls"};
  for (const char* h : heads) std::cout << std::right << std::setw(9) << h;
  std::cout << "\n" << std::fixed << std::setprecision(2);
  for (const report::ProgressPoint& p : progress.points) {
    std::cout << std::left << std::setw(7) << p.session_id << std::setw(18)
              << p.date.substr(0, 16) << std::setw(11) << p.controller << std::setw(10)
              << p.status << std::right;
    for (std::size_t i : shown) {
      if (i < measures.size() && std::isfinite(p.values[i])) {
        std::cout << std::setw(9) << p.values[i];
      } else {
        std::cout << std::setw(9) << "-";
      }
    }
    std::cout << "\n";
  }
  return 0;
}

}  // namespace

int ReportCommand(const std::vector<std::string>& argv) {
  if (!argv.empty() && argv[0] == "progress") {
    return Progress(std::vector<std::string>(argv.begin() + 1, argv.end()));
  }
  const Args args(argv, {"db", "sessions", "span", "pdf", "csv", "title"}, {});
  if (!args.Has("sessions")) throw UsageError("--sessions 1,2,3 is required");
  const std::vector<int64_t> ids = ParseIdList("sessions", args.String("sessions", ""));
  const auto pdf = args.Optional("pdf");
  const auto csv = args.Optional("csv");
  if (!pdf && !csv) throw UsageError("give --pdf OUT.pdf and/or --csv OUT.csv");
  if (pdf) CheckOutput("pdf", *pdf);
  if (csv) CheckOutput("csv", *csv);
  if (pdf && csv && std::filesystem::path(*pdf) == std::filesystem::path(*csv)) {
    throw UsageError("--pdf and --csv name the same file");
  }
  MetricsOptions options;
  options.dtw_span = ParseSpan(args.String("span", "0.6:3.5"));
  auto db = OpenDatabase(args, /*may_create=*/false);

  report::TrialComparison comparison;
  try {
    comparison = report::compareTrials(report::loadTrials(*db, ids), options);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  report::ReportInfo info;
  info.database = db->path();
  info.generated_at = UtcNow();
  if (auto title = args.Optional("title")) info.title = *title;

  std::vector<std::filesystem::path> parts;
  auto discard = [&] {
    std::error_code ec;
    for (const auto& p : parts) std::filesystem::remove(p, ec);
  };
  try {
    if (csv) {
      parts.emplace_back(*csv + ".part");
      std::ofstream out(parts.back(), std::ios::binary);
      out << report::comparisonCsv(comparison, info);
      out.close();
      if (!out) throw std::runtime_error("cannot write '" + *csv + "'");
    }
    if (pdf) {
      parts.emplace_back(*pdf + ".part");
      auto app = MakeGuiApplication();
      report::writeComparisonPdf(comparison, info, QString::fromStdString(parts.back().string()));
    }
  } catch (...) {
    discard();
    throw;
  }
  if (csv) std::filesystem::rename(*csv + ".part", *csv);
  if (pdf) std::filesystem::rename(*pdf + ".part", *pdf);

  std::cout << "report of " << comparison.trials.size() << " sessions, "
            << comparison.controllers.size() << " controllers";
  if (pdf) std::cout << " -> " << *pdf;
  if (csv) std::cout << " -> " << *csv;
  std::cout << "\nZMP in the support domain (%, mean over trials):\n  level";
  for (const auto& s : comparison.controllers) std::cout << std::setw(14) << s.controller;
  std::cout << "\n" << std::fixed << std::setprecision(1);
  for (std::size_t k = 0; k < kSupportLevels.size(); ++k) {
    std::cout << "  " << std::setw(4) << kSupportLevels[k] << "%";
    for (const auto& s : comparison.controllers) std::cout << std::setw(14) << s.support_pct[k].mean;
    std::cout << "\n";
  }
  return 0;
}

}  // namespace exo::cli
