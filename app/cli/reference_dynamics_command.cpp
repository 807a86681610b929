// exobalance-cli reference-dynamics [--hold GROUP,...] [--samples N] [--contact-height M] [--mjcf FILE]
//   [--clip FILE] [--json]
// --clip: a candidate reference in DeepMimic's format (default: the shipped walk).
// The reference gait's own balance without physics (core/sim/reference_dynamics.h): how far its
// cart-table ZMP lies from the ZMP of its full dynamics, and how often each is inside the feet.
// GROUP: arms, trunk, leg-frontal, root-rotation (held at the cycle mean while the rest plays).

#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/cli/cli_args.h"
#include "app/cli/commands.h"
#include "core/sim/mujoco_handles.h"
#include "core/sim/reference_dynamics.h"

namespace exo::cli {
namespace {

ReferenceDynamicsOptions HoldOption(const std::string& list) {
  ReferenceDynamicsOptions o;
  std::stringstream in(list);
  std::string group;
  while (std::getline(in, group, ',')) {
    if (group == "arms") {
      o.hold_arms = true;
    } else if (group == "trunk") {
      o.hold_trunk = true;
    } else if (group == "leg-frontal") {
      o.hold_leg_frontal = true;
    } else if (group == "root-rotation") {
      o.hold_root_rotation = true;
    } else if (!group.empty()) {
      throw UsageError("--hold: unknown joint group '" + group + "' (arms, trunk, leg-frontal, root-rotation)");
    }
  }
  return o;
}

nlohmann::json QuantilesJson(const Quantiles& q) { return {{"median", q.median}, {"p75", q.p75}, {"p90", q.p90}}; }

}  // namespace

int ReferenceDynamicsCommand(const std::vector<std::string>& argv) {
  const Args args(argv, {"hold", "samples", "contact-height", "mjcf", "clip"}, {"json"});
  ReferenceDynamicsOptions o = HoldOption(args.String("hold", ""));
  o.samples = static_cast<int>(args.Integer("samples", o.samples, 8, 1000000));
  o.contact_height_m = args.Number("contact-height", o.contact_height_m, 0.0, 0.2);
  const std::string mjcf = args.String("mjcf", DefaultModelPath());
  const std::string clip = args.String("clip", DefaultGaitPath());
  ReferenceDynamics r;
  try {
    r = AnalyseReferenceDynamics(mjcf, ReferenceGait::LoadDeepMimic(clip), o);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  const nlohmann::json j = {{"clip", clip},
                            {"samples", o.samples},
                            {"hold", args.String("hold", "")},
                            {"mass_kg", r.mass_kg},
                            {"offset_m", QuantilesJson(r.offset_m)},
                            {"sagittal_offset_m", QuantilesJson(r.sagittal_m)},
                            {"lateral_offset_m", QuantilesJson(r.lateral_m)},
                            {"cart_table_zmp_inside_pct", r.cart_table_inside_pct},
                            {"dynamic_zmp_inside_pct", r.dynamic_inside_pct},
                            {"cart_table_zmp_margin_m", QuantilesJson(r.cart_table_margin_m)},
                            {"dynamic_zmp_margin_m", QuantilesJson(r.dynamic_margin_m)}};
  if (args.Flag("json")) {
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::printf("%s played on %s (%.1f kg), %d phases%s\n", clip.c_str(), mjcf.c_str(), r.mass_kg, o.samples,
              args.Has("hold") ? (", holding " + args.String("hold", "")).c_str() : "");
  std::printf("cart-table ZMP to full-dynamics ZMP: median %.3f m, p75 %.3f, p90 %.3f "
              "(sagittal median %.3f, lateral %.3f)\n",
              r.offset_m.median, r.offset_m.p75, r.offset_m.p90, r.sagittal_m.median, r.lateral_m.median);
  std::printf("inside the loaded soles: cart-table ZMP %.1f %% (margin median %.3f m, p90 %.3f), "
              "full-dynamics ZMP %.1f %% (%.3f, %.3f)\n",
              r.cart_table_inside_pct, r.cart_table_margin_m.median, r.cart_table_margin_m.p90,
              r.dynamic_inside_pct, r.dynamic_margin_m.median, r.dynamic_margin_m.p90);
  return 0;
}

}  // namespace exo::cli
