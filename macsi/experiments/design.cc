#include "macsi/experiments/design.h"

#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include <spdlog/spdlog.h>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/experiments/parallel.h"
#include "macsi/experiments/run_files.h"

namespace macsi::experiments {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::pair<const char*, const char*> kConditions[] = {
    {"sgim", "unbiased"}, {"sgim", "biased"}, {"random", "unbiased"}, {"random", "biased"}};

double TQuantile975(int dof) {
  static const double t[] = {0, 12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                             2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                             2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof <= 0) return 0;
  return dof <= 30 ? t[dof] : 1.96;
}

std::string CondName(const std::string& s, const std::string& t) { return s + "_" + t; }

// Mean number of images recognised over all evaluations of a run: the area under its learning
// curve, normalised by the number of evaluations (higher = learns faster).
double CurveMean(const json& result) {
  double s = 0;
  int n = 0;
  for (const auto& e : result["evaluations"]) {
    s += e["correct"].get<double>();
    ++n;
  }
  return n ? s / n : 0;
}

json Stats(const std::vector<double>& v) {
  auto [m, ci] = MeanCi95(v);
  return {{"mean", m}, {"ci95", ci}, {"n", v.size()}, {"low", m - ci}, {"high", m + ci}};
}

// Stats of seed-paired differences, with whether their 95 % interval excludes zero.
json PairedStats(const std::vector<double>& d) {
  json s = Stats(d);
  s["excludes_zero"] = d.size() >= 2 && (s["low"].get<double>() > 0 || s["high"].get<double>() < 0);
  return s;
}

}  // namespace

std::pair<double, double> MeanCi95(const std::vector<double>& v) {
  if (v.empty()) return {0, 0};
  double m = 0;
  for (double x : v) m += x;
  m /= v.size();
  if (v.size() < 2) return {m, 0};
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  const double sd = std::sqrt(ss / (v.size() - 1));
  return {m, TQuantile975(static_cast<int>(v.size()) - 1) * sd / std::sqrt(static_cast<double>(v.size()))};
}

json RunCuriosityDesign(const CuriosityExperimentConfig& config, const DesignOptions& o) {
  EnsureDirectory(o.out);
  std::vector<ProcessRun> runs;
  for (const auto& [s, t] : kConditions) {
    for (int seed = o.first_seed; seed < o.first_seed + o.seeds; ++seed) {
      const fs::path dir = o.out / CondName(s, t) / ("seed_" + std::to_string(seed));
      if (fs::exists(dir / "result.json") && fs::exists(dir / "state.json")) {
        const json r = json::parse(ReadFile(dir / "result.json"));
        if (r["summary"]["steps"].get<int>() >= config.steps) continue;  // finished
      }
      ProcessRun run;
      run.name = CondName(s, t) + "/seed_" + std::to_string(seed);
      run.args = {"experiment", "curiosity", "--strategy", s, "--teacher", t, "--seed", std::to_string(seed),
                  "--evaldb", config.evaldb, "--quiet", "--no-plots"};
      if (fs::exists(dir / "state.json")) {
        run.args.insert(run.args.end(), {"--resume", dir.string()});
      } else {
        run.args.insert(run.args.end(), {"--out", dir.string()});
      }
      run.args.insert(run.args.end(), o.worker_args.begin(), o.worker_args.end());
      run.log_file = o.out / "logs" / (CondName(s, t) + "_seed_" + std::to_string(seed) + ".log");
      runs.push_back(run);
    }
  }
  spdlog::info("design: {} runs to do in {}", runs.size(), o.out.string());
  const auto results = RunProcesses(runs, o.jobs);
  int failed = 0;
  for (const auto& r : results) failed += r.exit_code != 0;
  if (failed) spdlog::error("design: {} of {} runs failed; see {}", failed, results.size(), (o.out / "logs").string());
  json agg = AggregateCuriosityDesign(o.out);
  if (o.plots) RunPlotScript("curiosity_plots.py", {o.out.string(), o.out.string()});
  if (failed) Fail("design: ", failed, " runs failed (logs in ", (o.out / "logs").string(), ")");
  return agg;
}

json AggregateCuriosityDesign(const fs::path& dir) {
  // results[cond][seed]
  std::map<std::string, std::map<int, json>> results;
  for (const auto& [s, t] : kConditions) {
    const fs::path cdir = dir / CondName(s, t);
    if (!fs::exists(cdir)) continue;
    for (const auto& e : fs::directory_iterator(cdir)) {
      const fs::path f = e.path() / "result.json";
      if (!fs::exists(f)) continue;
      json r = json::parse(ReadFile(f));
      results[CondName(s, t)][r["summary"]["seed"].get<int>()] = r;
    }
  }
  json agg;
  agg["conditions"] = json::object();
  for (const auto& [cond, runs] : results) {
    std::vector<double> fin, closed, cubes, push, tlt, ask, curve, wall, focus;
    bool all_closed = true;  // runs written before the closed-set count have none
    std::map<std::string, int> focus_objects;  // the most-chosen object of each run
    for (const auto& [seed, r] : runs) {
      const json& s = r["summary"];
      fin.push_back(s["final_correct"].get<double>());
      all_closed = all_closed && s.contains("final_closed_set_correct");
      closed.push_back(s.value("final_closed_set_correct", 0.0));
      cubes.push_back(s["share_per_object"].value("cubes", 0.0));
      push.push_back(s["share_per_action"]["push"].get<double>());
      tlt.push_back(s["share_per_action"]["take_lift_throw"].get<double>());
      ask.push_back(s["share_per_action"]["ask_human"].get<double>());
      curve.push_back(CurveMean(r));
      wall.push_back(s["wall_s"].get<double>());
      double top = 0;
      std::string top_object;
      for (const auto& [obj, share] : s["share_per_object"].items())
        if (share.get<double>() > top) top = share.get<double>(), top_object = obj;
      focus.push_back(top);
      ++focus_objects[top_object];
    }
    json final_f = json::object();
    for (const auto& [obj, v] : runs.begin()->second["evaluations"].back()["f_measure"].items()) {
      std::vector<double> vals;
      for (const auto& [seed, r] : runs) vals.push_back(r["evaluations"].back()["f_measure"].value(obj, 0.0));
      final_f[obj] = Stats(vals);
    }
    json per_object = json::object();
    for (const auto& [obj, v] : runs.begin()->second["summary"]["share_per_object"].items()) {
      std::vector<double> vals;
      for (const auto& [seed, r] : runs) vals.push_back(r["summary"]["share_per_object"].value(obj, 0.0));
      per_object[obj] = Stats(vals);
    }
    agg["conditions"][cond] = {{"final_correct", Stats(fin)},
                               {"final_closed_set_correct", all_closed ? Stats(closed) : json(nullptr)},
                               {"share_cubes", Stats(cubes)},
                               {"share_push", Stats(push)},    {"share_take_lift_throw", Stats(tlt)},
                               {"share_ask_human", Stats(ask)}, {"curve_mean_correct", Stats(curve)},
                               {"share_per_object", per_object}, {"wall_s", Stats(wall)}, {"seeds", runs.size()},
                               {"share_most_chosen_object", Stats(focus)}, {"most_chosen_object", focus_objects},
                               {"final_f_measure", final_f}};
  }
  // seed-paired differences
  auto paired = [&](const std::string& a, const std::string& b, auto metric) -> json {
    if (!results.count(a) || !results.count(b)) return nullptr;
    std::vector<double> d;
    for (const auto& [seed, ra] : results.at(a)) {
      auto it = results.at(b).find(seed);
      if (it != results.at(b).end()) d.push_back(metric(ra) - metric(it->second));
    }
    return PairedStats(d);
  };
  auto final_correct = [](const json& r) { return r["summary"]["final_correct"].get<double>(); };
  auto tlt = [](const json& r) { return r["summary"]["share_per_action"]["take_lift_throw"].get<double>(); };
  agg["paired"] = {
      {"sgim_minus_random_final_unbiased", paired("sgim_unbiased", "random_unbiased", final_correct)},
      {"sgim_minus_random_final_biased", paired("sgim_biased", "random_biased", final_correct)},
      {"sgim_minus_random_curve_unbiased", paired("sgim_unbiased", "random_unbiased", CurveMean)},
      {"sgim_minus_random_curve_biased", paired("sgim_biased", "random_biased", CurveMean)},
      {"sgim_take_lift_throw_biased_minus_unbiased", paired("sgim_biased", "sgim_unbiased", tlt)},
      {"sgim_curve_unbiased_minus_biased", paired("sgim_unbiased", "sgim_biased", CurveMean)},
      {"random_curve_unbiased_minus_biased", paired("random_unbiased", "random_biased", CurveMean)},
  };
  // SGIM-ACTS − random per evaluation, seed-paired: when in the run a lead is gained or lost
  agg["paired_over_time"] = json::object();
  for (const char* teacher : {"unbiased", "biased"}) {
    const std::string a = std::string("sgim_") + teacher, b = std::string("random_") + teacher;
    if (!results.count(a) || !results.count(b)) continue;
    std::map<int, std::vector<double>> by_step;
    for (const auto& [seed, ra] : results.at(a)) {
      auto it = results.at(b).find(seed);
      if (it == results.at(b).end()) continue;
      std::map<int, double> rb;
      for (const auto& e : it->second["evaluations"]) rb[e["step"].get<int>()] = e["correct"].get<double>();
      for (const auto& e : ra["evaluations"]) {
        auto jt = rb.find(e["step"].get<int>());
        if (jt != rb.end()) by_step[jt->first].push_back(e["correct"].get<double>() - jt->second);
      }
    }
    json rows = json::array();
    for (const auto& [step, d] : by_step) {
      json row = PairedStats(d);
      row["step"] = step;
      rows.push_back(row);
    }
    agg["paired_over_time"][std::string("sgim_minus_random_") + teacher] = rows;
  }
  WriteFileAtomic(dir / "design.json", agg.dump(2) + "\n");

  // report
  std::ostringstream md;
  md << std::fixed;
  md << "# Experiment III-B: the 2x2 design\n\nMean over seeds with the 95 % interval (Student's t).\n\n";
  md << "| condition | seeds | final correct /64 | closed set /64 | time on cubes | push | take-lift-throw | "
        "ask human |\n";
  md << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& [cond, c] : agg["conditions"].items()) {
    auto f = [&](const char* k, double scale, int prec) {
      if (c[k].is_null()) return std::string("–");
      std::ostringstream s;
      s << std::fixed << std::setprecision(prec) << scale * c[k]["mean"].get<double>() << " ± "
        << scale * c[k]["ci95"].get<double>();
      return s.str();
    };
    md << "| " << cond << " | " << c["seeds"] << " | " << f("final_correct", 1, 1) << " | "
       << f("final_closed_set_correct", 1, 1) << " | " << f("share_cubes", 100, 1) << " % | "
       << f("share_push", 100, 1) << " % | "
       << f("share_take_lift_throw", 100, 1) << " % | " << f("share_ask_human", 100, 1) << " % |\n";
  }
  md << "| paper, SGIM-ACTS unbiased | 1 | 57 | – | 54 % | 50.9 % | 23.7 % | 25.4 % |\n";
  md << "| paper, SGIM-ACTS biased | 1 | – | – | 51 % | 23.0 % | 40.5 % | 36.5 % |\n";
  md << "| paper, random | 1 | 50 | – | – | – | – | – |\n\n";
  md << "Closed set: the best entity's label taken even when the best view's likelihood is under the "
        "recogniser's unknown threshold (the final correct count answers \"unknown\" there).\n\n";
  md << "Focus and final f-measure per object (mean over seeds):\n\n";
  md << "| condition | time on its most-chosen object | most-chosen object (runs) | final f-measure per object |\n";
  md << "|---|---|---|---|\n";
  for (const auto& [cond, c] : agg["conditions"].items()) {
    std::ostringstream objs, fm;
    for (const auto& [o, n] : c["most_chosen_object"].items()) objs << o << " " << n << " ";
    for (const auto& [o, v] : c["final_f_measure"].items())
      fm << o << " " << std::setprecision(2) << v["mean"].get<double>() << " ";
    md << "| " << cond << " | " << std::setprecision(1) << 100 * c["share_most_chosen_object"]["mean"].get<double>()
       << " % | " << objs.str() << "| " << fm.str() << "|\n";
  }
  md << "\n";
  md << "Seed-paired differences (mean ± 95 % interval; *excludes zero* = significant):\n\n";
  for (const auto& [k, v] : agg["paired"].items()) {
    if (v.is_null()) continue;
    md << "- " << k << ": " << std::setprecision(3) << v["mean"].get<double>() << " ± " << v["ci95"].get<double>()
       << " (n = " << v["n"] << ")" << (v["excludes_zero"].get<bool>() ? " — excludes zero" : "") << "\n";
  }
  md << "\n![recognition over time](fig11_correct_over_time.png)\n";
  if (!agg["paired_over_time"].empty()) {
    md << "\nSGIM-ACTS − random per evaluation, seed-paired (images of 64; mean ± 95 % interval, * excludes "
          "zero):\n\n| step |";
    std::vector<std::string> teachers;
    for (const char* teacher : {"unbiased", "biased"}) {
      if (!agg["paired_over_time"].contains(std::string("sgim_minus_random_") + teacher)) continue;
      teachers.push_back(std::string("sgim_minus_random_") + teacher);
      md << " " << teacher << " teacher |";
    }
    md << "\n|---|";
    for (size_t i = 0; i < teachers.size(); ++i) md << "---|";
    md << "\n";
    std::map<int, std::map<std::string, json>> rows;  // step -> teacher -> stats
    for (const auto& t : teachers)
      for (const auto& row : agg["paired_over_time"][t]) rows[row["step"].get<int>()][t] = row;
    for (const auto& [step, by] : rows) {
      md << "| " << step << " |";
      for (const auto& t : teachers) {
        auto it = by.find(t);
        if (it == by.end()) {
          md << " – |";
          continue;
        }
        md << " " << std::showpos << std::setprecision(1) << it->second["mean"].get<double>() << std::noshowpos
           << " ± " << it->second["ci95"].get<double>() << (it->second["excludes_zero"].get<bool>() ? " *" : "") << " |";
      }
      md << "\n";
    }
    md << "\n![SGIM-ACTS minus random over time](fig11_difference.png)\n";
  }
  WriteFileAtomic(dir / "report.md", md.str());
  return agg;
}

}  // namespace macsi::experiments
