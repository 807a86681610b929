// exobalance-cli: the command-line face of ExoBalance.

#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "app/cli/cli_args.h"
#include "app/cli/clinic_commands.h"
#include "app/cli/commands.h"
#include "app/cli/recognizer_commands.h"

namespace {

const char* kUsage =
    "usage: exobalance-cli <command> [options]\n"
    "  simulate --controller position|admittance|bdmg|optimal [--protocol FILE] [--seconds S] [--seed N]\n"
    "           [--friction F] [--frames DIR] [--json] [--model FILE] [--bws SHARE] [--yield-on-overload]\n"
    "  evaluate --controller NAME [--model FILE] [--episodes N] [--seconds S] [--seed N] [--friction F] [--wearer auto|reference|bdmg] [--protocol FILE] [--compliance-at S] [--compliance-phases N] [--assist A] [--bws SHARE] [--yield-on-overload] [--json]\n"
    "  train --stage N [--resume CHECKPOINT] [--steps M] [--out DIR] [--init MODEL] [--seed S] [--batch STEPS] [--workers W] [--assist-adaptive START] [--heading-limit RAD] [--min-speed MPS] [--balance-shaping SIGMA] [--friction-low F] [--exo-position-share P] [--interaction-max N] [--yield-shaping N] [--speed-limit RAD_S]\n"
    "  plot-training --out PNG STAGE_CSV...   (reward curves of the curriculum stages, Figure 2)\n"
    "  reference-dynamics [--hold arms,trunk,leg-frontal,root-rotation] [--samples N] [--contact-height M] [--mjcf FILE] [--clip FILE] [--json]   (the reference's own ZMP, no physics)\n"
    "  patient add --db FILE --code C --name N --birth-year Y --sex female|male|other --height-m H --weight-kg W [--thigh-m L --shank-m L --diagnosis T --affected-side left|right|both|none --notes T --by WHO --json] | patient list --db FILE [--json]\n"
    "  protocol import --db FILE --file JSON [--by WHO --json] | protocol list --db FILE [--json]\n"
    "  session run --db FILE --controller position|admittance|bdmg [--patient CODE --protocol NAME|FILE --seconds S | --cycles N --seed N --friction F --bws SHARE --phase P --by WHO --notes T --realtime --json --backend sim|can --can-plugin socketcan|virtualcan --can-interface can0 --hw-config FILE --model FILE --wearer auto|reference|bdmg] | session list --db FILE [--patient CODE --json] | session show --db FILE --id N [--json]\n"
    "  report --db FILE --sessions 1,2,3 [--span 0.6:3.5] --pdf OUT.pdf --csv OUT.csv\n"
    "  export --db FILE --session N --format csv|json [--degrees] --out FILE\n"
    "  dataset collect --db FILE [--runs DIR --sources 1,2,3,4,eval --balance N,N,N,N,N --compliance N,N --seed N] | dataset summary --db FILE [--json]\n"
    "  recognizer train --db FILE [--out DIR --epochs N --lr R] | recognizer evaluate --db FILE [--models DIR --json]\n"
    "  corrector train --db FILE [--recognizer DIR --out DIR --pso-samples N --epochs N --compliance-objective strap|network] | corrector evaluate --db FILE [--json]\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string command = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  const std::map<std::string, int (*)(const std::vector<std::string>&)> commands = {
      {"dataset", exo::cli::DatasetCommand}, {"recognizer", exo::cli::RecognizerCommand}, {"corrector", exo::cli::CorrectorCommand},
      {"simulate", exo::cli::Simulate}, {"evaluate", exo::cli::Evaluate}, {"train", exo::cli::Train},
      {"plot-training", exo::cli::PlotTraining},
      {"reference-dynamics", exo::cli::ReferenceDynamicsCommand},
      {"patient", exo::cli::PatientCommand},
      {"protocol", exo::cli::ProtocolCommand},
      {"session", exo::cli::SessionCommand},
      {"report", exo::cli::ReportCommand},
      {"export", exo::cli::ExportCommand}};
  if (command == "--help" || command == "help") {
    std::cout << kUsage;
    return 0;
  }
  auto it = commands.find(command);
  if (it == commands.end()) {
    std::cerr << "exobalance-cli: unknown command '" << command << "'\n" << kUsage;
    return 2;
  }
  try {
    return it->second(args);
  } catch (const exo::cli::UsageError& e) {
    std::cerr << "exobalance-cli " << command << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "exobalance-cli " << command << ": error: " << e.what() << "\n";
    return 1;
  }
}
