// `macsi bench sim`: RGB-D frame rate as the experiments consume frames (render, read-back,
// metric depth, noise) and physics speed of the tabletop scene with robot, caregiver and the
// five objects of experiment III-B. Prints JSON.
#include <chrono>
#include <ctime>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "macsi/apps/commands.h"
#include "macsi/sim/world.h"

namespace macsi::apps {

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// CPU time of the whole process (every thread, llvmpipe's rasteriser threads included), s: on a
// busy machine wall time overstates the cost, CPU time does not.
double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

nlohmann::json RenderRate(int width, int height, int frames) {
  const sim::ObjectCatalogue cat = sim::LoadDefaultCatalogue();
  sim::SceneSpec scene = sim::MakeTableScene(sim::ExperimentIIIBObjects(), cat, 1, true);
  scene.camera.width = width;
  scene.camera.height = height;
  scene.camera.noise = true;
  auto world = sim::World::Create(scene, cat);
  world->Render(sim::kOverheadCamera);  // context creation and first upload outside the timing
  const auto t0 = Clock::now();
  const double c0 = ProcessCpuSeconds();
  for (int i = 0; i < frames; ++i) {
    world->Step(16);  // objects and robot keep still, but the scene is re-uploaded per frame
    world->Render(sim::kOverheadCamera);
  }
  const double s = Seconds(t0, Clock::now());
  const double cpu = ProcessCpuSeconds() - c0;
  return {{"width", width}, {"height", height}, {"frames", frames},
          {"frames_per_s", frames / s}, {"ms_per_frame", 1000.0 * s / frames},
          {"cpu_ms_per_frame", 1000.0 * cpu / frames}, {"frames_per_cpu_s", frames / cpu}};
}

}  // namespace

void AddBenchSim(CLI::App& bench) {
  auto frames = std::make_shared<int>(300);
  auto* cmd = bench.add_subcommand("sim", "RGB-D frames per second and physics speed of the tabletop world");
  cmd->add_option("--frames", *frames, "Frames rendered per resolution")->capture_default_str();
  cmd->callback([frames] {
    nlohmann::json out;
    // rendering includes physics steps between frames: subtract them using the physics figure
    const sim::ObjectCatalogue cat = sim::LoadDefaultCatalogue();
    auto world = sim::World::Create(sim::MakeTableScene(sim::ExperimentIIIBObjects(), cat, 1, true), cat);
    const int steps = 20000;
    const auto t0 = Clock::now();
    const double c0 = ProcessCpuSeconds();
    world->Step(steps);
    const double s = Seconds(t0, Clock::now());
    const double cpu = ProcessCpuSeconds() - c0;
    out["physics"] = {{"objects", 5}, {"timestep_s", world->timestep()}, {"steps", steps},
                      {"steps_per_s", steps / s}, {"real_time_factor", steps * world->timestep() / s},
                      {"real_time_factor_per_cpu_s", steps * world->timestep() / cpu}};
    const double step_ms = 1000.0 * s / steps * 16;
    for (auto [w, h] : {std::pair{320, 240}, std::pair{640, 480}}) {
      nlohmann::json r = RenderRate(w, h, *frames);
      const double render_ms = r["ms_per_frame"].get<double>() - step_ms;
      r["ms_per_frame_render_only"] = render_ms;
      r["frames_per_s_render_only"] = 1000.0 / render_ms;
      out["rgbd_" + std::to_string(w) + "x" + std::to_string(h)] = r;
    }
    std::printf("%s\n", out.dump(2).c_str());
  });
}

}  // namespace macsi::apps
