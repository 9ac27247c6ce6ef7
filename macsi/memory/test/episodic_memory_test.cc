#include "macsi/memory/episodic_memory.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "macsi/common/error.h"

namespace macsi::memory {
namespace {

namespace fs = std::filesystem;

EntityRecord Bear() {
  EntityRecord e;
  e.id = 7;
  e.category = Category::kObject;
  e.label = "red_bear";
  e.position = Vec3(0.35, 0.05, 0.06);
  e.last_seen_s = 12.5;
  e.on_table = true;
  e.view_ids = {3, 4, 9};
  return e;
}

TEST(EpisodicMemoryTest, InProcessUpsertQueryRemove) {
  EpisodicMemory m;
  m.Upsert(Bear());
  EntityRecord hand;
  hand.id = 2;
  hand.category = Category::kHumanPart;
  m.Upsert(hand);
  EXPECT_EQ(m.Entity(7)->label, "red_bear");
  EXPECT_EQ(m.EntityLabelled("red_bear")->id, 7);
  EXPECT_FALSE(m.EntityLabelled("cow").has_value());
  m.Remove(7);
  EXPECT_FALSE(m.Entity(7).has_value());
  EXPECT_EQ(m.snapshot().entities.size(), 1u);
}

TEST(EpisodicMemoryTest, PersistedUpdatesSurviveReopening) {
  const fs::path db = fs::temp_directory_path() / "macsi_memory_test.db";
  fs::remove(db);
  fs::remove(db.string() + "-wal");
  fs::remove(db.string() + "-shm");
  Snapshot written;
  {
    EpisodicMemory m(db);
    m.Upsert(Bear());
    EntityRecord e = Bear();
    e.id = 8;
    e.label = "cubes";
    e.view_ids = {};
    m.Upsert(e);
    m.Remove(8);
    m.SetTask("push red_bear");
    m.SetPeoplePresent({"caregiver"});
    m.SetStep(41);
    written = m.snapshot();
  }
  EpisodicMemory again(db);
  EXPECT_EQ(again.snapshot(), written);
  EXPECT_TRUE(again.persisted());
}

TEST(EpisodicMemoryTest, ForeignFileIsAClearError) {
  const fs::path p = fs::temp_directory_path() / "macsi_memory_not_a_db.db";
  { std::ofstream(p) << "this is not a database, just text that is long enough to be read as a header"; }
  EXPECT_THROW(EpisodicMemory m(p), Error);
  fs::remove(p);
}

}  // namespace
}  // namespace macsi::memory
