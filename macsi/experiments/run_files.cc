#include "macsi/experiments/run_files.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <iomanip>
#include <sstream>

#include <spdlog/spdlog.h>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"

#ifndef MACSI_PLOTS_DIR
#error "MACSI_PLOTS_DIR must be defined by the build"
#endif

namespace macsi::experiments {

namespace fs = std::filesystem;
using nlohmann::json;

bool RunFiles::HasState() const { return fs::exists(dir_ / "state.json"); }

RunFiles::State RunFiles::LoadState() const {
  const fs::path index = dir_ / "state.json";
  json j;
  try {
    j = json::parse(ReadFile(index));
  } catch (const json::exception& e) {
    Fail(index.string(), ": corrupt run state: ", e.what());
  }
  const fs::path gen = dir_ / "state" / j.at("generation").get<std::string>();
  State s;
  s.world = ReadFile(gen / "world.bin");
  s.appearance = ReadFile(gen / "appearance.bin");
  s.caregiver = ReadFile(gen / "caregiver.txt");
  try {
    s.curiosity = json::parse(ReadFile(gen / "curiosity.json"));
    s.loop = json::parse(ReadFile(gen / "loop.json"));
  } catch (const json::exception& e) {
    Fail(gen.string(), ": corrupt run state: ", e.what());
  }
  return s;
}

void RunFiles::SaveState(const State& s) {
  std::string previous;
  if (HasState()) {
    try {
      previous = json::parse(ReadFile(dir_ / "state.json")).at("generation").get<std::string>();
    } catch (const std::exception&) {
    }
  }
  const int next = previous.empty() ? 1 : std::stoi(previous) + 1;
  std::ostringstream name;
  name << std::setw(6) << std::setfill('0') << next;
  const fs::path gen = dir_ / "state" / name.str();
  WriteFileAtomic(gen / "world.bin", s.world);
  WriteFileAtomic(gen / "appearance.bin", s.appearance);
  WriteFileAtomic(gen / "caregiver.txt", s.caregiver);
  WriteFileAtomic(gen / "curiosity.json", s.curiosity.dump());
  WriteFileAtomic(gen / "loop.json", s.loop.dump());
  WriteFileAtomic(dir_ / "state.json", json{{"generation", name.str()}}.dump() + "\n");
  if (!previous.empty() && previous != name.str()) {
    std::error_code ec;
    fs::remove_all(dir_ / "state" / previous, ec);
  }
}

json SummariseRun(const json& config, const json& steps, const json& evaluations, double wall_s,
                  const std::vector<std::string>& objects) {
  json per_object = json::object(), per_action = json::object();
  for (const auto& o : objects) per_object[o] = 0.0;
  for (const auto& a : {"push", "take_lift_throw", "ask_human"}) per_action[a] = 0.0;
  int presents = 0, no_object = 0;
  for (const auto& s : steps) {
    per_object[s["object"].get<std::string>()] = per_object[s["object"].get<std::string>()].get<double>() + 1;
    per_action[s["strategy"].get<std::string>()] = per_action[s["strategy"].get<std::string>()].get<double>() + 1;
    if (s.contains("present")) ++presents;
    if (s.contains("note")) ++no_object;
  }
  const double n = std::max<size_t>(1, steps.size());
  for (auto& [k, v] : per_object.items()) v = v.get<double>() / n;
  for (auto& [k, v] : per_action.items()) v = v.get<double>() / n;
  json s;
  s["strategy"] = config.at("strategy");
  s["teacher"] = config.at("teacher");
  s["seed"] = config.at("seed");
  s["steps"] = steps.size();
  s["final_correct"] = evaluations.empty() ? 0 : evaluations.back()["correct"].get<int>();
  s["evaluation_images"] = evaluations.empty() ? 0 : evaluations.back()["total"].get<int>();
  s["final_closed_set_correct"] = evaluations.empty() ? 0 : evaluations.back().value("closed_set_correct", 0);
  s["share_per_object"] = per_object;
  s["share_per_action"] = per_action;
  s["presents_by_caregiver"] = presents;
  s["steps_without_single_object"] = no_object;
  s["wall_s"] = wall_s;
  return s;
}

json RunFiles::WriteResults(const json& config, const json& steps, const json& evaluations, double wall_s,
                            const std::vector<std::string>& objects) const {
  const json summary = SummariseRun(config, steps, evaluations, wall_s, objects);
  json result = {{"config", config}, {"steps", steps}, {"evaluations", evaluations}, {"summary", summary}};
  WriteFileAtomic(dir_ / "result.json", result.dump(1) + "\n");

  // timeline.csv: one row per step, with the latest evaluation
  std::ostringstream csv;
  csv << "step,object,strategy,actor,mode,competence,correct";
  for (const auto& o : objects) csv << ",f_" << o;
  csv << "\n";
  size_t e = 0;
  for (const auto& s : steps) {
    const int st = s["step"].get<int>();
    while (e + 1 < evaluations.size() && evaluations[e + 1]["step"].get<int>() <= st) ++e;
    const json& ev = evaluations.empty() ? json::object() : evaluations[e];
    csv << st << "," << s["object"].get<std::string>() << "," << s["strategy"].get<std::string>() << ","
        << s["actor"].get<std::string>() << "," << s["mode"].get<std::string>() << ","
        << s["competence"].get<double>() << "," << (ev.empty() ? 0 : ev["correct"].get<int>());
    for (const auto& o : objects) csv << "," << (ev.empty() ? 0.0 : ev["f_measure"].value(o, 0.0));
    csv << "\n";
  }
  WriteFileAtomic(dir_ / "timeline.csv", csv.str());

  // report.md
  std::ostringstream md;
  md << "# Experiment III-B run: " << (summary["strategy"] == "sgim" ? "SGIM-ACTS" : "random") << ", "
     << summary["teacher"].get<std::string>() << " teacher, seed " << summary["seed"] << "\n\n";
  md << "| | this run | paper (Ivaldi et al. 2014) |\n|---|---|---|\n";
  md << "| evaluation images recognised at the end | " << summary["final_correct"] << "/"
     << summary["evaluation_images"] << " | SGIM-ACTS 57/64, random 50/64 |\n";
  md << "| ... with the best entity taken even below the unknown threshold (closed set) | "
     << summary.value("final_closed_set_correct", 0) << "/" << summary["evaluation_images"] << " | - |\n";
  md << "| decision steps | " << summary["steps"] << " | 59 and 74 |\n";
  md << "| share of steps on the cubes | " << std::fixed << std::setprecision(1)
     << 100 * summary["share_per_object"].value("cubes", 0.0) << " % | 54 % (unbiased), 51 % (biased) |\n";
  const json& a = summary["share_per_action"];
  md << "| push / take-lift-throw / ask human | " << 100 * a["push"].get<double>() << " / "
     << 100 * a["take_lift_throw"].get<double>() << " / " << 100 * a["ask_human"].get<double>()
     << " % | unbiased 50.9 / 23.7 / 25.4 %, biased 23.0 / 40.5 / 36.5 % |\n";
  md << "| wall time | " << std::setprecision(0) << wall_s << " s | 60-90 min on the robot |\n\n";
  md << "Share of steps per object:";
  for (const auto& [k, v] : summary["share_per_object"].items())
    md << " " << k << " " << std::setprecision(1) << 100 * v.get<double>() << " %;";
  md << "\n\n![recognition over time](fig11_correct_over_time.png)\n\n";
  md << "![f-measure per object, chosen objects and actions](fig12_" << summary["strategy"].get<std::string>()
     << "_" << summary["teacher"].get<std::string>() << ".png)\n\n";
  md << "Files: `result.json` (per step: object, strategy, actor, competence, interests, recognition; per "
        "evaluation: correct images, f-measure per object; summary; resolved config), `timeline.csv`.\n";
  WriteFileAtomic(dir_ / "report.md", md.str());
  return summary;
}

bool RunPlotScript(const std::string& script, const std::vector<std::string>& args) {
  const char* env = std::getenv("MACSI_PLOTS");
  const fs::path path = fs::path(env && *env ? env : MACSI_PLOTS_DIR) / script;
  const char* python = "/usr/bin/python3";  // Debian's, which can import Debian's matplotlib
  if (!fs::exists(python) || !fs::exists(path)) {
    spdlog::warn("plots skipped: {} or {} is missing", python, path.string());
    return false;
  }
  std::vector<std::string> argv_s = {python, path.string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    execv(python, argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    spdlog::warn("plots: {} failed (exit {}); install python3-matplotlib", script, WEXITSTATUS(status));
    return false;
  }
  return true;
}

void RunFiles::WritePlots() const { RunPlotScript("curiosity_plots.py", {dir_.string(), dir_.string()}); }

}  // namespace macsi::experiments
