// Experiment III-B in-process and distributed (memory, sim, perception, curiosity and conductor
// as processes over DDS, started by `macsi launch`'s launcher): the same result.json but for
// wall time and paths. And a module process that dies stops the conductor, naming it; the run
// launched again resumes and ends as an uninterrupted one.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "macsi/caregiver/evaluation_database.h"
#include "macsi/common/file_io.h"
#include "macsi/experiments/curiosity_experiment.h"
#include "macsi/experiments/evaluation/evaluation_set.h"
#include "macsi/middleware/bag.h"
#include "macsi/middleware/launch.h"
#include "macsi/middleware/process.h"
#include "macsi/sim/catalogue.h"

namespace macsi::experiments {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kSteps = 3;

class DistributedCuriosityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::path(MACSI_TEST_BINARY_DIR) / ("distributed_test_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
    // a private DDS domain for this test process and its children
    ::setenv("MACSI_DOMAIN_ID", std::to_string(1 + ::getpid() % 230).c_str(), 1);
    caregiver::EvaluationDatabaseConfig db;
    db.images = 5;
    db.seed = 3;
    caregiver::RecordEvaluationDatabase(db, sim::LoadDefaultCatalogue(), *root_ / "evaldb");
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }

  static CuriosityExperimentConfig Config() {
    CuriosityExperimentConfig c;
    c.curiosity.strategies = CuriosityExperimentConfig::DefaultStrategies();
    c.steps = kSteps;
    c.eval_every = 2;
    c.seed = 5;
    c.objects = {"gray_dog", "yellow_car"};
    c.evaldb = (*root_ / "evaldb").string();
    return c;
  }

  // result.json without wall time and paths
  static json Comparable(const fs::path& run) {
    json r = json::parse(ReadFile(run / "result.json"));
    r["summary"].erase("wall_s");
    r["config"].erase("evaldb");
    return r;
  }

  // Writes the launch file of a distributed run into dir (out: dir/run).
  // With record, a `macsi record` process records the camera topics into dir/bag.
  static fs::path WriteLaunch(const fs::path& dir, int steps, bool record = false, bool resume = false) {
    fs::create_directories(dir);
    std::ofstream(dir / "memory.yaml") << "memory:\n  database: memory.db\n";
    std::ofstream(dir / "conductor.yaml")
        << "node:\n  required_peers: [sim, perception, curiosity, memory]\n  on_peer_death: stop\n"
        << "conductor:\n  out: run\n  steps: " << steps << "\n  seed: 5\n  eval_every: 2\n"
        << "  objects: [gray_dog, yellow_car]\n  evaldb: " << (*root_ / "evaldb").string()
        << "\n  plots: false\n  resume: " << (resume ? "true" : "false") << "\n";
    std::ofstream(dir / "launch.yaml") << "program: " << MACSI_BIN << "\nlog_dir: logs\nstop_timeout_s: 5\n"
                                       << "processes:\n";
    if (record)
      std::ofstream(dir / "launch.yaml", std::ios::app)
          << "  - {name: record, on_exit: ignore, command: [" << MACSI_BIN << ", record, --out, "
          << (dir / "bag").string() << ", --topics, camera/color/image_raw, camera/depth/image_raw, "
          << "camera/color/camera_info, camera/frame_info]}\n";
    std::ofstream(dir / "launch.yaml", std::ios::app)
        << "  - {name: memory, node: memory, config: memory.yaml, on_exit: ignore}\n"
        << "  - {name: sim, node: sim, on_exit: ignore}\n"
        << "  - {name: perception, node: perception, on_exit: ignore}\n"
        << "  - {name: curiosity, node: curiosity, on_exit: ignore}\n"
        << "  - {name: conductor, node: conductor, config: conductor.yaml, delay_s: " << (record ? 1 : 0) << "}\n";
    return dir / "launch.yaml";
  }

  static std::string Log(const fs::path& dir, const std::string& name) {
    std::ifstream in(dir / "logs" / (name + ".log"));
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  static fs::path* root_;
};

fs::path* DistributedCuriosityTest::root_ = nullptr;

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The in-process run of Config() into out.
void RunInProcess(const CuriosityExperimentConfig& c, const fs::path& out) {
  const appearance::AppearanceModel extractor(c.appearance);
  const EvaluationSet set(c.evaldb, extractor, c.still, HomeHandPositions(c.body));
  CuriosityRunOptions o;
  o.out = out;
  o.progress = false;
  o.plots = false;
  o.evaluator = [&set, &c](const appearance::AppearanceModel& m) { return EvaluationJson(set.Evaluate(m), c.objects); };
  RunCuriosityExperiment(c, o);
}

TEST_F(DistributedCuriosityTest, DistributedRunGivesTheInProcessResults) {
  const CuriosityExperimentConfig c = Config();
  auto t0 = std::chrono::steady_clock::now();
  RunInProcess(c, *root_ / "inproc");
  const double inproc_s = Seconds(t0);

  const fs::path dir = *root_ / "dist";
  t0 = std::chrono::steady_clock::now();
  {
    middleware::StopSignals stop;
    middleware::Launcher launcher(middleware::ReadLaunchFile(WriteLaunch(dir, kSteps, /*record=*/true)));
    EXPECT_EQ(launcher.Run(stop), 0) << Log(dir, "conductor");
  }
  const double dist_s = Seconds(t0);
  std::printf("smoke run of %d steps: in-process %.1f s, distributed (5 processes, launch to stop) %.1f s\n", kSteps,
              inproc_s, dist_s);
  ASSERT_TRUE(fs::exists(dir / "run" / "result.json")) << Log(dir, "conductor");
  const json a = Comparable(*root_ / "inproc");
  const json b = Comparable(dir / "run");
  EXPECT_EQ(a["steps"], b["steps"]);
  EXPECT_EQ(a["evaluations"], b["evaluations"]);
  EXPECT_EQ(a, b);
  EXPECT_EQ(b["steps"].size(), static_cast<size_t>(kSteps));
  // the memory node kept the episodic knowledge of the run
  EXPECT_TRUE(fs::exists(dir / "memory.db"));
  EXPECT_NE(Log(dir, "sim").find("node sim: stopped (Terminated)"), std::string::npos) << Log(dir, "sim");
  // the sim published every look on the camera topics: the recorded bag replays them (at least
  // the pre and post looks of each step)
  middleware::BagRgbdSource bag(dir / "bag");
  int frames = 0;
  while (std::optional<RgbdFrame> f = bag.Next()) {
    EXPECT_EQ(f->bgr.size(), cv::Size(640, 480));
    EXPECT_FALSE(f->depth.empty());
    ++frames;
  }
  EXPECT_GE(frames, 2 * kSteps) << Log(dir, "record");
}

// Seconds since midnight (local time) of a log line's "[YYYY-MM-DD HH:MM:SS.mmm]" stamp, or -1.
double LogTimeOfDay(const std::string& line) {
  std::smatch m;
  if (!std::regex_search(line, m, std::regex("\\[\\d{4}-\\d\\d-\\d\\d (\\d\\d):(\\d\\d):(\\d\\d\\.\\d+)\\]")))
    return -1;
  return std::stoi(m[1]) * 3600.0 + std::stoi(m[2]) * 60.0 + std::stod(m[3]);
}

double TimeOfDay(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm local{};
  ::localtime_r(&tt, &local);
  const double frac = std::chrono::duration<double>(t - std::chrono::system_clock::from_time_t(tt)).count();
  return local.tm_hour * 3600.0 + local.tm_min * 60.0 + local.tm_sec + frac;
}

TEST_F(DistributedCuriosityTest, ConductorStopsNamingAModuleThatDiedAndTheRunResumes) {
  const fs::path dir = *root_ / "death";
  middleware::StopSignals stop;
  middleware::Launcher launcher(middleware::ReadLaunchFile(WriteLaunch(dir, 50)));
  // kill the perception process once the run has completed a step
  std::chrono::system_clock::time_point killed_at{};
  std::thread killer([&] {
    const auto t0 = std::chrono::steady_clock::now();
    while (Seconds(t0) < 120 && !fs::exists(dir / "run" / "state.json"))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const std::string pid_line = Log(dir, "perception");
    std::smatch m;
    if (std::regex_search(pid_line, m, std::regex("pid ([0-9]+)"))) {
      killed_at = std::chrono::system_clock::now();
      ::kill(std::stoi(m[1]), SIGKILL);
    }
  });
  const int status = launcher.Run(stop);
  killer.join();
  const std::string log = Log(dir, "conductor");
  EXPECT_EQ(status, 3) << log;
  ASSERT_NE(killed_at, std::chrono::system_clock::time_point{}) << "the run never completed a step";
  // the conductor stops with a message naming the module, within 2 s of its death
  std::istringstream lines(log);
  std::string line, stopped;
  while (std::getline(lines, line))
    if (line.find("the run stopped") != std::string::npos) stopped = line;
  ASSERT_FALSE(stopped.empty()) << log;
  EXPECT_NE(log.find("'perception'"), std::string::npos) << log;
  double noticed_s = LogTimeOfDay(stopped) - TimeOfDay(killed_at);
  if (noticed_s < -43200) noticed_s += 86400;  // past midnight
  std::printf("perception killed: the conductor stopped %.2f s later\n%s\n", noticed_s, stopped.c_str());
  EXPECT_LT(noticed_s, 2.0) << log;
  // the run folder keeps the completed steps (one, or two when the loaded machine delayed the kill)
  ASSERT_TRUE(fs::exists(dir / "run" / "result.json"));
  const size_t completed = json::parse(ReadFile(dir / "run" / "result.json"))["steps"].size();
  EXPECT_GE(completed, 1u);
  ASSERT_LT(completed, static_cast<size_t>(kSteps)) << "the kill came too late to test the resume";

  // launched again with resume, the run continues: the same results as uninterrupted
  {
    middleware::Launcher again(middleware::ReadLaunchFile(WriteLaunch(dir, kSteps, false, /*resume=*/true)));
    EXPECT_EQ(again.Run(stop), 0) << Log(dir, "conductor");
  }
  RunInProcess(Config(), *root_ / "inproc_for_resume");
  EXPECT_EQ(Comparable(*root_ / "inproc_for_resume"), Comparable(dir / "run"));
}

}  // namespace
}  // namespace macsi::experiments
