// `macsi launch`: the memory node and a probe client as processes, logs per process, clean stop.
#include <signal.h>

#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "macsi/common/error.h"
#include "macsi/middleware/launch.h"
#include "macsi/middleware/test/test_util.h"

namespace macsi::middleware {
namespace {

using testing::PeerPath;
using testing::ReadText;
using testing::ScratchDir;
using testing::UseOwnDomain;

void WriteFile(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

TEST(Launch, MemoryNodeAndProbeRunAndStopCleanly) {
  const int domain = UseOwnDomain();
  const auto dir = ScratchDir("launch");
  WriteFile(dir / "memory.yaml", "memory:\n  database: run/memory.db\n");
  std::filesystem::create_directories(dir / "run");
  WriteFile(dir / "probe.yaml", "node:\n  required_peers: [memory]\nmemory_probe:\n  entities: 15\n");
  WriteFile(dir / "run.yaml", "domain_id: " + std::to_string(domain) + "\nprogram: " + PeerPath() +
                                  "\nlog_dir: logs\nprocesses:\n"
                                  "  - {name: memory, node: memory, config: memory.yaml, on_exit: restart}\n"
                                  "  - {name: probe, node: memory_probe, config: probe.yaml, delay_s: 0.3}\n");
  StopSignals stop;
  Launcher launcher(ReadLaunchFile(dir / "run.yaml"));
  EXPECT_EQ(launcher.Run(stop), 0);
  const std::string probe = ReadText(dir / "logs" / "probe.log");
  const std::string memory = ReadText(dir / "logs" / "memory.log");
  EXPECT_NE(probe.find("15 of 15 updates acknowledged, 15 found"), std::string::npos) << probe;
  EXPECT_NE(memory.find("node memory: stopped (Terminated)"), std::string::npos) << memory;
  // the memory database holds the probe's entities
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "memory.db"));
}

TEST(Launch, SigtermStopsEveryProcess) {
  const int domain = UseOwnDomain();
  const auto dir = ScratchDir("launch_sigterm");
  WriteFile(dir / "memory.yaml", "memory:\n  database: memory.db\n");
  WriteFile(dir / "run.yaml", "domain_id: " + std::to_string(domain) + "\nprogram: " + PeerPath() +
                                  "\nstop_timeout_s: 5\nprocesses:\n"
                                  "  - {name: memory, node: memory, config: memory.yaml, on_exit: restart}\n"
                                  "  - {name: other, command: [/bin/sleep, '30'], on_exit: ignore}\n");
  StopSignals stop;  // blocks SIGTERM in this thread and the next ones
  Launcher launcher(ReadLaunchFile(dir / "run.yaml"));
  std::thread terminator([] {
    std::this_thread::sleep_for(std::chrono::seconds(2));
    ::kill(::getpid(), SIGTERM);
  });
  const auto t0 = std::chrono::steady_clock::now();
  const int status = launcher.Run(stop);
  terminator.join();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(status, 0);
  EXPECT_LT(s, 10);
  const std::string memory = ReadText(dir / "logs" / "memory.log");
  EXPECT_NE(memory.find("node memory: stopped (Terminated)"), std::string::npos) << memory;
}

TEST(Launch, RestartsAreBoundedThenTheRunStops) {
  const auto dir = ScratchDir("launch_restart");
  WriteFile(dir / "run.yaml",
            "processes:\n"
            "  - {name: flaky, command: [/bin/sh, -c, 'echo run; exit 4'], on_exit: restart, max_restarts: 2}\n"
            "  - {name: other, command: [/bin/sleep, '30']}\n");
  StopSignals stop;
  Launcher launcher(ReadLaunchFile(dir / "run.yaml"));
  EXPECT_EQ(launcher.Run(stop), 4);  // flaky's status, once its restarts are spent
  const std::string log = ReadText(dir / "logs" / "flaky.log");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 3) << log;
}

TEST(Launch, BadLaunchFilesAreOneErrorEach) {
  const auto dir = ScratchDir("launch_bad");
  auto error_of = [&](const std::string& text) {
    WriteFile(dir / "bad.yaml", text);
    try {
      ReadLaunchFile(dir / "bad.yaml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("processes:\n  - {name: a, node: memory, colour: red}\n").find("colour"), std::string::npos);
  EXPECT_NE(error_of("processes:\n  - {node: memory}\n").find("name"), std::string::npos);
  EXPECT_NE(error_of("processes:\n  - {name: a, node: memory, command: [x]}\n").find("exactly one"),
            std::string::npos);
  EXPECT_NE(error_of("processes:\n  - {name: a, node: memory}\n  - {name: a, node: memory}\n").find("twice"),
            std::string::npos);
  EXPECT_NE(error_of("processes:\n  - {name: a, node: memory, on_exit: explode}\n").find("on_exit"),
            std::string::npos);
  EXPECT_NE(error_of("processes: []\n").find("no processes"), std::string::npos);
}

}  // namespace
}  // namespace macsi::middleware
