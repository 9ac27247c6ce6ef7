// `macsi bench caregiver`: wall time of each caregiver behaviour against its simulated duration
// (target: wall <= simulated / 10), with the five objects of experiment III-B, no observer (the
// experiment's frame rendering and perception are its own cost). Prints JSON.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>

#include <nlohmann/json.hpp>

#include "macsi/apps/commands.h"
#include "macsi/caregiver/caregiver.h"

namespace macsi::apps {

namespace {

using Clock = std::chrono::steady_clock;

struct Samples {
  std::vector<double> sim, wall, cpu;
  int failures = 0;
};

// This process's CPU time, s: unlike wall time, not inflated by other jobs on the machine.
double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

void AddBenchCaregiver(CLI::App& bench) {
  auto rounds = std::make_shared<int>(2);
  auto seed = std::make_shared<uint64_t>(1);
  auto* cmd = bench.add_subcommand("caregiver", "Wall time vs simulated duration of present, show and manipulate");
  cmd->add_option("--rounds", *rounds, "Rounds over the five objects per teacher")->capture_default_str();
  cmd->add_option("--seed", *seed, "Seed")->capture_default_str();
  cmd->callback([rounds, seed] {
    const sim::ObjectCatalogue cat = sim::LoadDefaultCatalogue();
    nlohmann::json out;
    std::map<std::string, Samples> all;
    for (const char* teacher : {"unbiased", "biased"}) {
      sim::SceneSpec scene;
      scene.seed = *seed;
      for (const std::string& id : sim::ExperimentIIIBObjects()) {
        sim::ObjectPlacement p;
        p.id = id;
        scene.objects.push_back(p);
      }
      auto world = sim::World::Create(scene, cat);
      if (std::string(teacher) == "unbiased") {
        // the physics alone, for comparison (the machine may be shared)
        const auto t0 = Clock::now();
        world->Step(5000);
        const double s = std::chrono::duration<double>(Clock::now() - t0).count();
        out["physics_idle_real_time_factor"] = 5000 * world->timestep() / s;
      }
      caregiver::CaregiverConfig config;
      config.teacher = caregiver::ParseTeacherProfile(teacher);
      caregiver::Caregiver cg(*world, config);
      TimeObserver none;
      Rng rng = Rng::Stream(*seed, "bench_caregiver");
      for (int r = 0; r < *rounds; ++r) {
        for (const std::string& id : sim::ExperimentIIIBObjects()) {
          for (const char* what : {"present", "show", "manipulate"}) {
            const auto t0 = Clock::now();
            const double c0 = CpuSeconds();
            caregiver::BehaviourOutcome o;
            if (std::string(what) == "present") o = cg.Present(id, none, rng);
            else if (std::string(what) == "show") o = cg.Show(id, none, rng);
            else o = cg.Manipulate(id, none, rng);
            const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
            const double cpu = CpuSeconds() - c0;
            for (const std::string& key : {std::string(what), std::string(what) + "/" + teacher}) {
              all[key].sim.push_back(o.duration_s);
              all[key].wall.push_back(wall);
              all[key].cpu.push_back(cpu);
              if (!o.success) ++all[key].failures;
            }
          }
        }
      }
    }
    bool met = true;
    for (const auto& [key, s] : all) {
      double sim_total = 0, wall_total = 0, cpu_total = 0, worst = 1e9;
      std::vector<double> ratios;
      for (size_t i = 0; i < s.sim.size(); ++i) {
        sim_total += s.sim[i];
        wall_total += s.wall[i];
        cpu_total += s.cpu[i];
        ratios.push_back(s.sim[i] / s.wall[i]);
        worst = std::min(worst, s.sim[i] / s.wall[i]);
      }
      const bool ok = sim_total / wall_total >= 10;
      if (key.find('/') == std::string::npos) met = met && ok;
      out["behaviours"][key] = {{"runs", s.sim.size()},
                                {"failures", s.failures},
                                {"median_simulated_s", Median(s.sim)},
                                {"median_wall_s", Median(s.wall)},
                                {"simulated_over_wall", sim_total / wall_total},
                                {"simulated_over_cpu", sim_total / cpu_total},
                                {"median_simulated_over_wall", Median(ratios)},
                                {"worst_simulated_over_wall", worst},
                                {"target_wall_le_simulated_over_10", ok}};
    }
    out["target_met"] = met;
    out["note"] = "wall time counts other jobs sharing the machine; cpu time is this process's own";
    std::printf("%s\n", out.dump(2).c_str());
  });
}

}  // namespace macsi::apps
