#include "app/cli/command_table.h"

#include <sstream>

#include "app/wiring/controllers.h"

namespace exo::cli {
namespace {

constexpr std::size_t kUsageWidth = 100;
constexpr std::size_t kAny = CommandSpec::kAnyCount;

OptionSpec Req(std::string name, std::string value) { return {std::move(name), std::move(value), true}; }
OptionSpec Opt(std::string name, std::string value) { return {std::move(name), std::move(value), false}; }
OptionSpec Switch(std::string name) { return {std::move(name), "", false}; }

std::string ControllerChoice() {
  std::string s;
  for (const std::string& n : app::ControllerNames()) s += (s.empty() ? "" : "|") + n;
  return s;
}

CommandSpec Clinic(std::string command, std::string sub, std::vector<OptionSpec> options,
                   std::string note = {}) {
  CommandSpec c;
  c.program = Program::kClinic;
  c.command = std::move(command);
  c.sub = std::move(sub);
  c.options = std::move(options);
  c.note = std::move(note);
  for (const OptionSpec& o : c.options) c.clinic_database |= o.name == "db";
  return c;
}

CommandSpec Lab(std::string command, std::string sub, std::vector<OptionSpec> options,
                std::string note = {}) {
  CommandSpec c = Clinic(std::move(command), std::move(sub), std::move(options), std::move(note));
  c.program = Program::kLab;
  c.clinic_database = false;  // the lab's --db is a process database (dataset, recognizer, ...)
  return c;
}

CommandSpec WithPositionals(CommandSpec c, std::string shown, std::size_t min, std::size_t max) {
  c.positionals = std::move(shown);
  c.min_positionals = min;
  c.max_positionals = max;
  return c;
}

std::vector<CommandSpec> MakeTable() {
  const std::string controllers = ControllerChoice();
  const OptionSpec db = Opt("db", "FILE");
  const OptionSpec by = Opt("by", "WHO");
  const OptionSpec json = Switch("json");
  const std::vector<OptionSpec> patient_fields = {
      Opt("sex", "female|male|other"), Opt("height-m", "H"), Opt("weight-kg", "W"),
      Opt("thigh-m", "L"), Opt("shank-m", "L"), Opt("diagnosis", "TEXT"),
      Opt("affected-side", "left|right|both|none"), Opt("notes", "TEXT")};
  std::vector<OptionSpec> patient_add = {Req("code", "C"), Req("name", "N"),
                                         Req("birth-year", "Y"), Req("sex", "female|male|other"),
                                         Req("height-m", "H"), Req("weight-kg", "W")};
  for (std::size_t i = 3; i < patient_fields.size(); ++i) patient_add.push_back(patient_fields[i]);
  patient_add.insert(patient_add.end(), {by, db, json});
  std::vector<OptionSpec> patient_edit = {Req("code", "C"), Opt("name", "N"), Opt("birth-year", "Y")};
  patient_edit.insert(patient_edit.end(), patient_fields.begin(), patient_fields.end());
  patient_edit.insert(patient_edit.end(), {by, db, json});

  std::vector<CommandSpec> t;
  // --- the clinic: exobalance-cli ---
  t.push_back(Clinic("patient", "add", patient_add));
  t.push_back(Clinic("patient", "edit", patient_edit, "changes only the fields given; audited"));
  t.push_back(Clinic("patient", "list", {db, json}));
  t.push_back(Clinic("patient", "show", {Req("code", "C"), db, json}));
  t.push_back(Clinic("protocol", "import", {Req("file", "JSON"), by, db, json}));
  t.push_back(Clinic("protocol", "list", {db, json}));
  t.push_back(Clinic("protocol", "show", {Req("name", "NAME"), db, json}));
  t.push_back(Clinic(
      "session", "run",
      {Req("controller", controllers), Opt("patient", "CODE"), Opt("protocol", "NAME|FILE"),
       Opt("seconds", "S"), Opt("cycles", "N"), Opt("seed", "N"), Opt("friction", "F"),
       Opt("bws", "SHARE"), Opt("phase", "P"), Opt("model", "FILE"),
       Opt("wearer", "auto|reference|bdmg"), Opt("backend", "sim|can"),
       Opt("can-plugin", "socketcan|virtualcan"), Opt("can-interface", "can0"),
       Opt("hw-config", "FILE"), Opt("notes", "TEXT"), Opt("frames", "DIR"),
       Opt("frame-every", "N"), by, Switch("realtime"), db, json},
      "--seconds S or --cycles N, not both"));
  t.push_back(Clinic("session", "list", {Opt("patient", "CODE"), db, json}));
  t.push_back(Clinic("session", "show", {Req("id", "N"), db, json}));
  t.push_back(Clinic("report", "",
                     {Req("sessions", "1,2,3"), Opt("span", "0.6:3.5"), Opt("pdf", "OUT.pdf"),
                      Opt("csv", "OUT.csv"), Opt("title", "TEXT"), db},
                     "Table 11, DTW, forces; --pdf and/or --csv"));
  t.push_back(Clinic("report", "progress",
                     {Req("patient", "CODE"), Opt("pdf", "OUT.pdf"), Opt("csv", "OUT.csv"), db},
                     "each session's figures by date: trend plots (PDF), table (CSV, stdout)"));
  t.push_back(Clinic("export", "",
                     {Req("session", "N"), Req("format", "csv|json|mot"), Req("out", "FILE"),
                      Switch("degrees"), Switch("identified"), by, db},
                     "pseudonymised (patient code) unless --identified; .mot in degrees"));
  t.push_back(WithPositionals(Clinic("import", "", {by, db, json},
                                     "a bundle of 'export --format json' into this database"),
                              "BUNDLE.json", 1, 1));
  t.push_back(WithPositionals(
      Clinic("dtw", "", {Opt("column", "NAME"), Opt("window", "N"), json},
             "A, B: one number per line, or CSV with a header (--column picks the column)"),
      "A B", 2, 2));
  t.push_back(Clinic("simulate", "",
                     {Opt("controller", controllers), Opt("protocol", "FILE"), Opt("seconds", "S"),
                      Opt("cycles", "N"), Opt("seed", "N"), Opt("friction", "F"),
                      Opt("bws", "SHARE"), Opt("phase", "P"), Opt("model", "FILE"),
                      Opt("wearer", "auto|reference|bdmg"), Opt("strength", "PCT"),
                      Opt("trajectory", "learned|clip"), Opt("frames", "DIR"),
                      Opt("frame-every", "N"), Switch("yield-on-overload"), json}));
  // --- the lab: exobalance-lab ---
  t.push_back(Lab("train", "",
                  {Req("stage", "N"), Opt("resume", "CHECKPOINT"), Opt("steps", "M"),
                   Opt("out", "DIR"), Opt("init", "MODEL"), Opt("seed", "S"),
                   Opt("batch", "STEPS"), Opt("workers", "W"), Opt("update-threads", "T"), Opt("fvp-fraction", "F"),
                   Opt("assist-adaptive", "START"), Opt("heading-limit", "RAD"),
                   Opt("min-speed", "MPS"), Opt("interaction-max", "N"),
                   Opt("yield-shaping", "N"), Opt("speed-limit", "RAD_S"),
                   Opt("strength", "PCT"), Opt("position-share", "P"),
                   Opt("admittance-share", "P"), Opt("learned-gait", "FILE"),
                   Switch("profile")}));
  t.push_back(Lab("learned-gait", "",
                  {Opt("model", "FILE"), Opt("episodes", "N"), Opt("seconds", "S"),
                   Opt("seed", "N"), Opt("bins", "B"), Opt("settle", "S"), Opt("out", "FILE")},
                  "position control's trajectory from the BDMG's walk"));
  t.push_back(Lab("evaluate", "",
                  {Opt("controller", controllers), Opt("model", "FILE"), Opt("episodes", "N"),
                   Opt("seconds", "S"), Opt("seed", "N"), Opt("friction", "F"),
                   Opt("wearer", "auto|reference|bdmg"), Opt("protocol", "FILE"),
                   Opt("compliance-at", "S"), Opt("compliance-phases", "N"), Opt("assist", "A"),
                   Opt("bws", "SHARE"), Opt("strength", "PCT"), Opt("trajectory", "learned|clip"),
                   Switch("yield-on-overload"), json}));
  t.push_back(WithPositionals(
      Lab("plot-training", "", {Req("out", "PNG"), Opt("title", "TEXT"), Switch("overlay")},
          "reward curves of the curriculum stages, Figure 2"),
      "STAGE_CSV...", 1, kAny));
  t.push_back(Lab("reference-dynamics", "",
                  {Opt("hold", "arms,trunk,leg-frontal,root-rotation"), Opt("samples", "N"),
                   Opt("contact-height", "M"), Opt("mjcf", "FILE"), Opt("clip", "FILE"), json},
                  "the reference's own ZMP, no physics"));
  t.push_back(Lab("dataset", "collect",
                  {Req("db", "FILE"), Opt("runs", "DIR"), Opt("sources", "1,2,3,4,eval"),
                   Opt("balance", "N,N,N,N,N"), Opt("compliance", "N,N"), Opt("seed", "N"),
                   Opt("eval-policy", "FILE"), Opt("max-steps", "N")}));
  t.push_back(Lab("dataset", "summary", {Req("db", "FILE"), json}));
  t.push_back(Lab("recognizer", "train",
                  {Req("db", "FILE"), Opt("out", "DIR"), Opt("which", "balance|compliance|both"),
                   Opt("epochs", "N"), Opt("batch", "N"), Opt("lr", "R"), Opt("final-lr", "R"),
                   Opt("seed", "N"), Opt("split-seed", "N"), Opt("test-fraction", "F")}));
  t.push_back(Lab("recognizer", "evaluate",
                  {Req("db", "FILE"), Opt("models", "DIR"), Opt("samples", "held-out|all"), json}));
  t.push_back(Lab("corrector", "train",
                  {Req("db", "FILE"), Opt("recognizer", "DIR"), Opt("out", "DIR"),
                   Opt("pso-samples", "N"), Opt("epochs", "N"), Opt("batch", "N"),
                   Opt("lr", "R"), Opt("seed", "N"), Opt("split-seed", "N"),
                   Opt("test-fraction", "F"), Opt("compliance-objective", "strap|network")}));
  t.push_back(Lab("corrector", "evaluate",
                  {Req("db", "FILE"), Opt("recognizer", "DIR"), Opt("model", "FILE"), json}));
  return t;
}

std::string OptionText(const OptionSpec& o) {
  std::string s = "--" + o.name;
  if (!o.value.empty()) s += " " + o.value;
  return o.required ? s : "[" + s + "]";
}

}  // namespace

std::string_view ProgramName(Program program) {
  return program == Program::kClinic ? "exobalance-cli" : "exobalance-lab";
}

const std::vector<CommandSpec>& CommandSpecs() {
  static const std::vector<CommandSpec> table = MakeTable();
  return table;
}

const CommandSpec* FindCommandSpec(std::string_view command, std::string_view sub) {
  for (const CommandSpec& c : CommandSpecs()) {
    if (c.command == command && c.sub == sub) return &c;
  }
  return nullptr;
}

std::vector<std::string> Subcommands(std::string_view command) {
  std::vector<std::string> subs;
  for (const CommandSpec& c : CommandSpecs()) {
    if (c.command == command && !c.sub.empty()) subs.push_back(c.sub);
  }
  return subs;
}

bool FindProgram(std::string_view command, Program* program) {
  for (const CommandSpec& c : CommandSpecs()) {
    if (c.command == command) {
      *program = c.program;
      return true;
    }
  }
  return false;
}

std::string Synopsis(const CommandSpec& spec) {
  std::string head = spec.command + (spec.sub.empty() ? "" : " " + spec.sub);
  std::vector<std::string> words;
  for (const OptionSpec& o : spec.options) {
    if (o.required) words.push_back(OptionText(o));
  }
  for (const OptionSpec& o : spec.options) {
    if (!o.required) words.push_back(OptionText(o));
  }
  if (!spec.positionals.empty()) words.push_back(spec.positionals);
  // "  " + head + " " starts each line; continuation lines are indented under the first word
  const std::string indent(2 + head.size() + 1, ' ');
  std::string out = head, line = "  " + head;
  for (const std::string& w : words) {
    if (line.size() + 1 + w.size() > kUsageWidth && line.size() > indent.size()) {
      out += '\n';
      out.append(indent, 2);  // (not "\n" + substr: GCC 12 warns falsely, -Wrestrict)
      line = indent;
    } else {
      out += " ";
      line += " ";
    }
    out += w;
    line += w;
  }
  return out;
}

std::string Usage(Program program) {
  std::ostringstream s;
  s << "usage: " << ProgramName(program) << " <command> [options]\n";
  if (program == Program::kClinic) {
    s << "  --db FILE may come before or after the command; without it the clinic database is\n"
         "  $XDG_DATA_HOME/exobalance/exobalance.db (~/.local/share/exobalance/exobalance.db when\n"
         "  XDG_DATA_HOME is unset), the GUI's. Bad input exits with code 2 and writes nothing.\n";
  } else {
    s << "  the research commands (training, evaluation, the recognizer and corrector data);\n"
         "  the clinic's commands are exobalance-cli's.\n";
  }
  for (const CommandSpec& c : CommandSpecs()) {
    if (c.program != program) continue;
    std::string text = Synopsis(c);
    // each line of the synopsis indented by two
    std::string indented = "  ";
    for (char ch : text) {
      indented += ch;
      if (ch == '\n') indented += "  ";
    }
    s << indented << "\n";
    if (!c.note.empty()) s << "      # " << c.note << "\n";
  }
  return s.str();
}

}  // namespace exo::cli
