// The memory node as a process: killed mid-run and restarted, it keeps every acknowledged update.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "macsi/memory/episodic_memory.h"
#include "macsi/middleware/memory_service.h"
#include "macsi/middleware/process.h"
#include "macsi/middleware/test/test_util.h"

namespace macsi::middleware {
namespace {

using testing::PeerPath;
using testing::ReadText;
using testing::ScratchDir;
using testing::UseOwnDomain;

memory::EntityRecord Entity(int64_t id) {
  memory::EntityRecord e;
  e.id = id;
  e.category = memory::Category::kObject;
  e.label = "toy_" + std::to_string(id);
  e.position = Vec3(0.3, 0.001 * static_cast<double>(id), 0.05);
  e.last_seen_s = static_cast<double>(id);
  e.on_table = true;
  e.view_ids = {id, id + 1};
  return e;
}

TEST(MemoryNode, KilledMidRunAndRestartedKeepsEveryAcknowledgedUpdate) {
  UseOwnDomain();
  const auto dir = ScratchDir("memory_node");
  std::ofstream(dir / "memory.yaml") << "memory:\n  database: memory.db\n";
  const std::vector<std::string> argv = {PeerPath(), "node", "memory", "--config", (dir / "memory.yaml").string()};
  auto server = std::make_unique<ChildProcess>(argv, dir / "memory.log");

  Participant p("experiment", {});
  MemoryClientConfig cc;
  cc.retry_period_s = 0.3;
  cc.timeout_s = 30;
  MemoryClient client(p, "experiment-1", cc);
  ASSERT_TRUE(client.WaitForServer(20)) << ReadText(dir / "memory.log");

  // updates flow while another thread kills the server (SIGKILL: no clean shutdown) and restarts it
  std::atomic<int> acked_count{0};
  std::atomic<bool> killed{false};
  std::thread killer([&] {
    while (acked_count < 40) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    server->Signal(SIGKILL);
    server->Wait(5);
    killed = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    server = std::make_unique<ChildProcess>(argv, dir / "memory.log");
  });
  std::set<int64_t> acked;
  int64_t last_step_acked = -1;
  for (int64_t i = 0; i < 120; ++i) {
    if (client.Upsert(Entity(i))) {
      acked.insert(i);
      ++acked_count;
    }
    if (i % 10 == 0 && client.SetStep(i)) last_step_acked = i;
  }
  killer.join();
  ASSERT_TRUE(killed);
  // every update was eventually acknowledged: the client retried across the restart
  EXPECT_EQ(acked.size(), 120u);
  ASSERT_TRUE(client.SetTask("learn the cubes"));
  ASSERT_TRUE(client.SetPeoplePresent({"caregiver"}));
  ASSERT_TRUE(client.Remove(7));
  acked.erase(7);

  // the restarted server answers from what it persisted
  const auto snap = client.Snapshot();
  ASSERT_TRUE(snap);
  std::set<int64_t> ids;
  for (const auto& e : snap->entities) {
    ids.insert(e.id);
    EXPECT_EQ(e, Entity(e.id));
  }
  EXPECT_EQ(ids, acked);
  EXPECT_EQ(snap->step, last_step_acked);
  EXPECT_EQ(snap->current_task, "learn the cubes");
  const auto one = client.Entity(42);
  ASSERT_TRUE(one && *one);
  EXPECT_EQ(**one, Entity(42));
  const auto gone = client.Entity(7);
  ASSERT_TRUE(gone);
  EXPECT_FALSE(*gone);

  // a clean stop, then the database read directly: the same content
  EXPECT_EQ(server->Stop(10), 0) << ReadText(dir / "memory.log");
  memory::EpisodicMemory direct(dir / "memory.db");
  const memory::Snapshot disk = direct.snapshot();
  EXPECT_EQ(disk.entities.size(), acked.size());
  EXPECT_EQ(disk.people_present, std::vector<std::string>{"caregiver"});
  const std::string log = ReadText(dir / "memory.log");
  EXPECT_NE(log.find("stopped"), std::string::npos) << log;
}

TEST(MemoryNode, BadConfigIsOneErrorLine) {
  UseOwnDomain();
  const auto dir = ScratchDir("memory_bad_config");
  std::ofstream(dir / "memory.yaml") << "memory:\n  databse: memory.db\n";
  ChildProcess server({PeerPath(), "node", "memory", "--config", (dir / "memory.yaml").string()}, dir / "log");
  EXPECT_EQ(server.Wait(20), 2);
  EXPECT_NE(ReadText(dir / "log").find("databse"), std::string::npos) << ReadText(dir / "log");
}

}  // namespace
}  // namespace macsi::middleware
