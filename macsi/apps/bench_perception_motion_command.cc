// `macsi bench perception-motion`: per-frame cost of the motion perception pipeline (workspace,
// dense flow, feature tracking, grouping, entity tracking, static segmentation when due, and the
// robot/human/object categorisation) at 640x480 on one core. Frames are rendered beforehand: a
// synthetic tabletop with a robot hand (with proprioception), a caregiver hand and three objects,
// and, when opencv-doc is installed, vtest.avi resized to 640x480 (people walking, no depth).
// Prints JSON: wall-clock and thread CPU time per frame (the CPU figure is the one-core cost; the
// wall figure also counts time other processes held the core).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "macsi/apps/commands.h"
#include "macsi/common/random.h"
#include "macsi/perception/categories/scene_perception.h"
#include "macsi/perception/motion/frame_sources.h"
#include "macsi/perception/motion/synthetic_scene.h"

namespace macsi::apps {

namespace {

using Clock = std::chrono::steady_clock;
using namespace macsi::perception;

struct Recorded {
  std::vector<RgbdFrame> frames;
  std::vector<Proprioception> proprioception;  // empty: no robot
};

Recorded SyntheticTabletop(int frames) {
  Recorded rec;
  Rng rng(5);
  SyntheticNoise noise;
  noise.depth_sigma_per_m2 = 0.0015;
  noise.depth_step_per_m2 = 0.0028;
  noise.hole_rate = 1;
  noise.edge_dropout = 0.2;
  for (int f = 0; f < frames; ++f) {
    const double t = f / 30.0;
    SyntheticScene scene;
    scene.camera = OverheadCamera();
    for (int i = 0; i < 3; ++i) {
      SyntheticBody o;
      o.half_size = Vec3(0.03 + 0.01 * i, 0.03, 0.025 + 0.01 * i);
      o.pose.translation() = Vec3(0.5 + 0.12 * i, -0.2 + 0.2 * i, o.half_size.z());
      o.label = static_cast<uint16_t>(i + 1);
      scene.bodies.push_back(o);
    }
    SyntheticBody robot;
    robot.ellipsoid = true;
    robot.half_size = Vec3(0.045, 0.035, 0.025);
    const Vec3 pr(0.6 + 0.15 * std::cos(1.3 * t), -0.05 + 0.25 * std::sin(1.3 * t), 0.14);
    const Vec3 vr(-0.15 * 1.3 * std::sin(1.3 * t), 0.25 * 1.3 * std::cos(1.3 * t), 0);
    robot.pose.translation() = pr;
    robot.label = 4;
    SyntheticBody human = robot;
    human.pose.translation() = Vec3(0.85 + 0.08 * std::sin(2.1 * t), 0.25 * std::sin(0.9 * t + 1), 0.12);
    human.label = 5;
    scene.bodies.push_back(robot);
    scene.bodies.push_back(human);
    SyntheticFrame s = RenderSynthetic(scene, noise, &rng);
    s.frame.index = f;
    s.frame.time_s = t;
    rec.frames.push_back(std::move(s.frame));
    Proprioception p;
    p.time_s = t;
    p.hands[static_cast<int>(Arm::kRight)].pose.translation() = pr;
    p.hands[static_cast<int>(Arm::kRight)].linear_velocity = vr;
    rec.proprioception.push_back(p);
  }
  return rec;
}

Recorded Vtest(const std::filesystem::path& video, int frames) {
  Recorded rec;
  if (!std::filesystem::exists(video)) return rec;
  FrameSourceOptions o;
  o.first_frame = 100;
  o.last_frame = 100 + frames - 1;
  VideoFileSource src(video, o);
  while (auto f = src.Next()) {
    cv::Mat small;
    cv::resize(f->bgr, small, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
    f->bgr = small;
    f->camera.intrinsics = DefaultIntrinsics(640, 480);
    rec.frames.push_back(std::move(*f));
  }
  return rec;
}

// CPU time of the calling thread, ms: on a shared machine the wall clock also counts the time
// other processes held the core; with one OpenCV thread all the work runs on this thread.
double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

nlohmann::json Run(const Recorded& rec, int repeats) {
  std::vector<double> ms, cpu_ms;
  MotionStageTimes sum;
  int static_frames = 0;
  for (int r = 0; r < repeats; ++r) {
    ScenePerception perception{ScenePerceptionConfig{}};
    for (size_t i = 0; i < rec.frames.size(); ++i) {
      const Proprioception* p = rec.proprioception.empty() ? nullptr : &rec.proprioception[i];
      const auto t0 = Clock::now();
      const double c0 = ThreadCpuMs();
      const SceneEntities scene = perception.Process(rec.frames[i], p);
      cpu_ms.push_back(ThreadCpuMs() - c0);
      ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      const MotionStageTimes& t = perception.motion().last_times();
      sum.workspace += t.workspace;
      sum.features += t.features;
      sum.flow += t.flow;
      sum.grouping += t.grouping;
      sum.entities += t.entities;
      sum.static_segmentation += t.static_segmentation;
      sum.seeding += t.seeding;
      static_frames += scene.static_segmentation;
    }
  }
  const double n = static_cast<double>(ms.size());
  double mean = 0;
  for (double x : ms) mean += x;
  mean /= n;
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  double cpu_mean = 0;
  for (double x : cpu_ms) cpu_mean += x;
  cpu_mean /= n;
  std::vector<double> cpu_sorted = cpu_ms;
  std::sort(cpu_sorted.begin(), cpu_sorted.end());
  return {{"frames", ms.size()},
          {"cpu_ms_per_frame_mean", cpu_mean},
          {"cpu_ms_per_frame_median", cpu_sorted[cpu_sorted.size() / 2]},
          {"cpu_ms_per_frame_p95", cpu_sorted[static_cast<size_t>(0.95 * (cpu_sorted.size() - 1))]},
          {"frames_per_s_one_core_cpu", 1000.0 / cpu_mean},
          {"width", rec.frames.front().bgr.cols},
          {"height", rec.frames.front().bgr.rows},
          {"depth", rec.frames.front().has_depth()},
          {"ms_per_frame_mean", mean},
          {"ms_per_frame_median", sorted[sorted.size() / 2]},
          {"ms_per_frame_p95", sorted[static_cast<size_t>(0.95 * (sorted.size() - 1))]},
          {"frames_per_s_wall", 1000.0 / mean},
          {"static_segmentation_frames", static_frames},
          {"stage_ms_mean",
           {{"workspace", sum.workspace / n}, {"features", sum.features / n}, {"flow", sum.flow / n},
            {"grouping", sum.grouping / n}, {"entities", sum.entities / n},
            {"static_segmentation", sum.static_segmentation / n}, {"seeding", sum.seeding / n}}}};
}

}  // namespace

void AddBenchPerceptionMotion(CLI::App& bench) {
  auto frames = std::make_shared<int>(150);
  auto repeats = std::make_shared<int>(2);
  auto threads = std::make_shared<int>(1);
  auto video = std::make_shared<std::string>("/usr/share/doc/opencv-doc/examples/data/vtest.avi");
  auto* cmd = bench.add_subcommand("perception-motion",
                                   "Frames per second of the motion perception pipeline at 640x480");
  cmd->add_option("--frames", *frames, "Frames per sequence")->capture_default_str();
  cmd->add_option("--repeats", *repeats, "Passes over each sequence")->capture_default_str();
  cmd->add_option("--threads", *threads, "OpenCV threads (1 = one core)")->capture_default_str();
  cmd->add_option("--video", *video, "A video to time too (skipped when absent)")->capture_default_str();
  cmd->callback([=] {
    cv::setNumThreads(*threads);
    nlohmann::json out;
    out["threads"] = *threads;
    out["target_frames_per_s"] = 30;
    out["synthetic_tabletop_rgbd"] = Run(SyntheticTabletop(*frames), *repeats);
    const Recorded v = Vtest(*video, *frames);
    if (!v.frames.empty()) out["vtest_640x480_colour_only"] = Run(v, *repeats);
    std::printf("%s\n", out.dump(2).c_str());
  });
}

}  // namespace macsi::apps
