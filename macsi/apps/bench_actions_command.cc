// `macsi bench actions`: per action type, the median simulated duration and the wall-clock time
// per action, with the rendering the experiments need while the robot acts (an overhead RGB-D
// frame every period of simulated time). The scene is experiment III-B's: its five objects, one
// on the table at a seeded place, the others on the storage shelf. Prints JSON.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <sstream>

#include <nlohmann/json.hpp>

#include "macsi/action/executor.h"
#include "macsi/apps/commands.h"
#include "macsi/apps/list_option.h"
#include "macsi/body/mujoco_body.h"
#include "macsi/common/random.h"
#include "macsi/sim/world.h"
#include "macsi/sim/world_query.h"

namespace macsi::apps {

namespace {

using Clock = std::chrono::steady_clock;

// CPU seconds of this process: unlike wall time, not inflated by other jobs on a shared machine.
double CpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

void AddBenchActions(CLI::App& bench) {
  struct Options {
    std::string actions = "push_left,push_right,take,throw,rotate,observe,give,put_on";
    int trials = 5, width = 640, height = 480;
    double period = 0.1;
    uint64_t seed = 1;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = bench.add_subcommand("actions", "Simulated duration and wall time per robot action, rendering as the experiments do");
  cmd->add_option("--actions", opt->actions, "Comma-separated action types")->capture_default_str();
  cmd->add_option("--trials", opt->trials, "Trials per action (objects and places vary)")->capture_default_str();
  cmd->add_option("--width", opt->width, "Overhead frame width during actions")->capture_default_str();
  cmd->add_option("--height", opt->height, "Overhead frame height during actions")->capture_default_str();
  cmd->add_option("--period", opt->period, "Simulated seconds between rendered frames (0: no rendering)")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Seed of the objects and places")->capture_default_str();
  cmd->callback([opt] {
    const sim::ObjectCatalogue cat = sim::LoadDefaultCatalogue();
    const std::vector<std::string>& ids = sim::ExperimentIIIBObjects();
    const std::vector<std::string> actions = SplitList(opt->actions);
    nlohmann::json out;
    out["rendering"] = {{"width", opt->width}, {"height", opt->height}, {"period_s", opt->period}};
    out["trials"] = opt->trials;
    double worst_ratio = 0;
    for (const std::string& type : actions) {
      std::vector<double> sim_s, wall_s, cpu_s, ratio;
      int successes = 0, frames = 0;
      Rng rng = Rng::Stream(opt->seed, "bench_actions/" + type);
      for (int trial = 0; trial < opt->trials; ++trial) {
        // the III-B scene, one object on the table
        sim::SceneSpec spec;
        spec.seed = opt->seed * 1000 + static_cast<uint64_t>(trial);
        spec.camera.width = opt->width;
        spec.camera.height = opt->height;
        const int on_table = rng.UniformInt(static_cast<int>(ids.size()));
        for (int i = 0; i < static_cast<int>(ids.size()); ++i) {
          sim::ObjectPlacement p;
          p.id = ids[i];
          if (i == on_table) {
            p.position = Vec2(rng.Uniform(0.30, 0.42), rng.Uniform(-0.18, 0.18));
            p.yaw_rad = rng.Uniform(-0.5, 0.5);
          }
          spec.objects.push_back(p);
        }
        auto world = sim::World::Create(spec, cat);
        body::MujocoBody body(*world);
        action::ActionExecutor executor(body);
        const sim::WorldQuery query(*world);
        const std::string& id = ids[on_table];
        const Pose pose = query.ObjectPose(id);
        const double top = query.ObjectTopHeight(id);
        action::ActionRequest request;
        request.type = type;
        request.target = Vec3(pose.translation().x(), pose.translation().y(), 2.0 / 3.0 * top);
        for (const auto& [name, e] : executor.chains().AllParams(type)) {
          if (name == "object_top") request.params["object_top"] = top;
          if (name == "yaw") request.params["yaw"] = YawOf(pose.linear());
        }
        if (type == "put_on") request.points["place"] = Vec3(0.40, request.target.y() >= 0 ? 0.12 : -0.12, 0.0);
        request.label = world->object_spec(id).name;
        if (opt->period > 0) world->Render(sim::kOverheadCamera);  // the renderer's context, outside the timing
        int rendered = 0;
        TimeObserver observer = opt->period > 0 ? TimeObserver(opt->period, [&](double) {
          world->Render(sim::kOverheadCamera);
          ++rendered;
        })
                                                : TimeObserver();
        const auto t0 = Clock::now();
        const double c0 = CpuSeconds();
        const action::ActionOutcome o = executor.Execute(request, observer);
        const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
        cpu_s.push_back(CpuSeconds() - c0);
        sim_s.push_back(o.duration_s);
        wall_s.push_back(wall);
        ratio.push_back(o.duration_s / std::max(wall, 1e-9));
        successes += o.success;
        frames += rendered;
      }
      const double r = Median(sim_s) / std::max(Median(wall_s), 1e-9);
      worst_ratio = worst_ratio == 0 ? r : std::min(worst_ratio, r);
      out["actions"][type] = {{"median_sim_duration_s", Median(sim_s)},
                              {"median_wall_s", Median(wall_s)},
                              {"median_cpu_s", Median(cpu_s)},
                              {"sim_over_cpu", Median(sim_s) / std::max(Median(cpu_s), 1e-9)},
                              {"sim_over_wall", r},
                              {"meets_10x", r >= 10.0},
                              {"success_rate", static_cast<double>(successes) / opt->trials},
                              {"frames_rendered", frames}};
    }
    out["slowest_sim_over_wall"] = worst_ratio;
    out["note"] = "wall time counts other jobs sharing the machine; cpu time is this process's own";
    std::printf("%s\n", out.dump(2).c_str());
  });
}

}  // namespace macsi::apps
