// exobalance-lab plot-training --out PNG [--title TEXT] [--overlay] STAGE_CSV...  (the paper's
// Figure 2 over all stages) Each CSV is a `train` log; its curve is drawn against the cumulative
// environment steps of the stages before it, labelled by its folder name. --overlay: every curve
// from step 0, to compare runs of the same stage (seeds, code versions).

#include <QtGui/QGuiApplication>

#include <filesystem>
#include <iostream>

#include "app/cli/cli_args.h"
#include "app/cli/commands.h"
#include "app/wiring/training_plot.h"

namespace exo::cli {

int PlotTraining(const std::vector<std::string>& argv) {
  std::vector<std::string> options, csvs;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    if (argv[i] == "--overlay") {
      options.push_back(argv[i]);
    } else if (argv[i].rfind("--", 0) == 0) {
      options.push_back(argv[i]);
      if (i + 1 < argv.size()) options.push_back(argv[++i]);
    } else {
      csvs.push_back(argv[i]);
    }
  }
  const Args args(options, {"out", "title"}, {"overlay"});
  if (!args.Has("out") || csvs.empty()) throw UsageError("usage: plot-training --out PNG CSV...");
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  int qt_argc = 1;
  char qt_name[] = "exobalance-cli";
  char* qt_argv[] = {qt_name, nullptr};
  QGuiApplication gui(qt_argc, qt_argv);
  std::vector<app::RewardCurve> curves;
  double offset = 0;
  for (const std::string& csv : csvs) {
    if (!std::filesystem::exists(csv)) throw UsageError("training log '" + csv + "' does not exist");
    app::RewardCurve c = app::ReadRewardCurve(csv, std::filesystem::path(csv).parent_path().filename().string());
    for (double& s : c.steps) s += offset;
    if (!c.steps.empty() && !args.Flag("overlay")) offset = c.steps.back();
    curves.push_back(std::move(c));
  }
  const std::string out = args.String("out", "");
  app::WriteRewardPlot(curves, out, args.String("title", "BDMG training: mean episode return per stage"));
  std::cout << out << "\n";
  return 0;
}

}  // namespace exo::cli
