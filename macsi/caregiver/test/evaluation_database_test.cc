// The evaluation database: 64 whole frames, one object at rest on the table in each, hand out of
// view, labels only, every object often enough, no two images alike, deterministic per seed.
#include "macsi/caregiver/evaluation_database.h"

#include <filesystem>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <unistd.h>

#include "macsi/caregiver/test/test_util.h"
#include "macsi/common/file_io.h"
#include "macsi/sim/ground_truth.h"

namespace macsi::caregiver {
namespace {

namespace fs = std::filesystem;
using testing::Toys;

fs::path TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("macsi_caregiver_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

EvaluationDatabaseConfig SmallCamera(int images, uint64_t seed) {
  EvaluationDatabaseConfig c;
  c.images = images;
  c.seed = seed;
  c.camera.width = 320;
  c.camera.height = 240;
  return c;
}

TEST(EvaluationDatabaseTest, SixtyFourImagesOfFiveObjectsEachAtRestWithTheHandAway) {
  const fs::path dir = TempDir("full");
  EvaluationDatabaseConfig config = SmallCamera(64, 17);
  int checked = 0;
  std::set<std::string> placements;
  const auto summary = RecordEvaluationDatabase(
      config, Toys(), dir, [&](int done, int total, const EvaluationImage& image, const sim::World& w) {
        EXPECT_EQ(total, 64);
        EXPECT_EQ(done, checked + 1);
        // exactly one object on the table, the labelled one, at rest; the others on the shelf
        for (const auto& s : sim::ground_truth::ObjectStates(w)) {
          const bool on_table = s.pose.translation().x() < w.config().table.x_max;
          EXPECT_EQ(on_table, s.id == image.object) << image.image << ": " << s.id;
          EXPECT_LT(s.max_body_speed, 0.005) << image.image << ": " << s.id << " moves";
        }
        EXPECT_TRUE(image.placement.success) << image.placement.Describe();
        placements.insert(image.object + "/" + image.placement.side);
        ++checked;
      });
  EXPECT_EQ(checked, 64);
  ASSERT_EQ(summary.images.size(), 64u);

  // labels.json: only the object of each image, in order
  const auto labels = ReadEvaluationLabels(dir);
  ASSERT_EQ(labels.size(), 64u);
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir / "labels.json"));
  for (const auto& e : j["images"]) EXPECT_EQ(e.size(), 2u) << "labels hold more than the object id: " << e.dump();
  std::map<std::string, int> per_object;
  std::set<std::string> hashes;
  for (const auto& [image, object] : labels) {
    ++per_object[object];
    ASSERT_TRUE(fs::exists(dir / image / "rgb.png")) << image;
    ASSERT_TRUE(fs::exists(dir / image / "depth.png")) << image;
    ASSERT_TRUE(fs::exists(dir / image / "camera.json")) << image;
    const RgbdFrame f = ReadRgbdFrame(dir / image);
    EXPECT_EQ(f.bgr.cols, 320);
    EXPECT_TRUE(f.has_depth());
    hashes.insert(ReadFile(dir / image / "rgb.png"));
  }
  EXPECT_EQ(hashes.size(), 64u) << "two images are identical";
  EXPECT_EQ(per_object.size(), 5u);
  for (const auto& [object, n] : per_object) EXPECT_GE(n, 8) << object;
  EXPECT_GE(placements.size(), 12u) << "too few distinct (object, side) placements";
  // no two images nearly alike either: every pair differs in many pixels
  std::vector<cv::Mat> images;
  for (const auto& [image, object] : labels) images.push_back(cv::imread((dir / image / "rgb.png").string()));
  int min_diff = 1 << 30;
  for (size_t a = 0; a < images.size(); ++a)
    for (size_t b = a + 1; b < images.size(); ++b) {
      cv::Mat d;
      cv::absdiff(images[a], images[b], d);
      cv::Mat gray;
      cv::cvtColor(d, gray, cv::COLOR_BGR2GRAY);
      min_diff = std::min(min_diff, cv::countNonZero(gray > 20));
    }
  EXPECT_GT(min_diff, 50) << "two images differ in fewer than 50 pixels";
  fs::remove_all(dir);
}

TEST(EvaluationDatabaseTest, DeterministicForASeed) {
  const fs::path a = TempDir("a"), b = TempDir("b");
  EvaluationDatabaseConfig c = SmallCamera(3, 3);
  c.objects = {"red_bear", "cubes", "violet_sphere"};
  RecordEvaluationDatabase(c, Toys(), a);
  RecordEvaluationDatabase(c, Toys(), b);
  EXPECT_EQ(ReadFile(a / "labels.json"), ReadFile(b / "labels.json"));
  for (int i = 0; i < 3; ++i) {
    char name[8];
    std::snprintf(name, sizeof(name), "%03d", i);
    EXPECT_TRUE(ReadFile(a / name / "rgb.png") == ReadFile(b / name / "rgb.png")) << name;
    EXPECT_TRUE(ReadFile(a / name / "depth.png") == ReadFile(b / name / "depth.png")) << name;
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(EvaluationDatabaseTest, BadRequestsAreErrors) {
  const fs::path d = TempDir("bad");
  EvaluationDatabaseConfig c = SmallCamera(3, 1);
  EXPECT_THROW(RecordEvaluationDatabase(c, Toys(), d), Error) << "3 images cannot show 5 objects";
  c.images = 5;
  c.objects = {"red_bear", "red_beer"};
  EXPECT_THROW(RecordEvaluationDatabase(c, Toys(), d), Error);
  fs::remove_all(d);
}

}  // namespace
}  // namespace macsi::caregiver
