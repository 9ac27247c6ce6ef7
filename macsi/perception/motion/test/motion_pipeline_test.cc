#include "macsi/perception/motion/motion_pipeline.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "macsi/perception/motion/frame_sources.h"
#include "macsi/perception/motion/synthetic_scene.h"
#include "macsi/perception/motion/test/visp_dataset.h"

namespace macsi::perception {
namespace {

struct Person {
  std::string name;
  std::map<int, cv::Point2f> keys;  // frame -> position
  std::optional<cv::Point2f> At(int frame) const {
    if (keys.empty() || frame < keys.begin()->first || frame > keys.rbegin()->first) return std::nullopt;
    auto hi = keys.lower_bound(frame);
    if (hi->first == frame) return hi->second;
    auto lo = std::prev(hi);
    const float t = float(frame - lo->first) / float(hi->first - lo->first);
    return lo->second + (hi->second - lo->second) * t;
  }
};

std::vector<Person> ReadPeople(const std::filesystem::path& path, int* count) {
  std::ifstream f(path);
  EXPECT_TRUE(f) << path;
  std::vector<Person> people;
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    std::string name;
    is >> name;
    if (name == "count") {
      is >> *count;
      continue;
    }
    Person p{name, {}};
    int frame;
    float x, y;
    while (is >> frame >> x >> y) p.keys[frame] = {x, y};
    people.push_back(std::move(p));
  }
  return people;
}

// opencv-doc's vtest.avi: people walking in a square, filmed from above. No depth: the whole view
// is workspace and proto-objects come from motion alone.
TEST(MotionPipelineTest, VtestPeopleAreTrackedWithStableIds) {
  const std::filesystem::path video = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
  if (!std::filesystem::exists(video)) GTEST_SKIP() << "opencv-doc is not installed (apt install opencv-doc)";
  int count = 0;
  const std::vector<Person> people = ReadPeople(testing::TestdataDir() / "vtest_people.txt", &count);
  ASSERT_EQ(static_cast<int>(people.size()), count);

  FrameSourceOptions opt;
  opt.first_frame = 100;
  opt.last_frame = 200;
  VideoFileSource source(video, opt);
  MotionPipeline pipeline{MotionPipelineConfig{}};
  // per person: frame -> ids of visible entities whose box holds the person
  std::map<std::string, std::map<int, std::set<int>>> hits;
  const char* dump = std::getenv("MACSI_TEST_DUMP_DIR");
  while (auto frame = source.Next()) {
    const SceneEntities scene = pipeline.Process(*frame);
    const int index = static_cast<int>(frame->index);
    for (const Person& p : people) {
      const auto pos = p.At(index);
      if (!pos) continue;
      for (const SceneEntity& e : scene.entities) {
        if (!e.visible) continue;
        const cv::Rect grown(e.box.x - 10, e.box.y - 10, e.box.width + 20, e.box.height + 20);
        if (grown.contains(cv::Point(cvRound(pos->x), cvRound(pos->y)))) hits[p.name][index].insert(e.id);
      }
    }
    if (dump && index % 10 == 0)
      cv::imwrite(std::string(dump) + "/vtest_" + std::to_string(index) + ".png", DrawSceneEntities(frame->bgr, scene));
  }
  int tracked = 0;
  for (const Person& p : people) {
    // the longest run of consecutive frames through which one id holds the person
    int best = 0, best_id = 0;
    std::map<int, int> run;  // id -> current run length
    for (int f = p.keys.begin()->first; f <= p.keys.rbegin()->first; ++f) {
      std::map<int, int> next;
      for (int id : hits[p.name][f]) next[id] = (run.count(id) ? run[id] : 0) + 1;
      run = std::move(next);
      for (const auto& [id, n] : run)
        if (n > best) {
          best = n;
          best_id = id;
        }
    }
    std::printf("[vtest] %-2s longest id run %3d frames (id %d)\n", p.name.c_str(), best, best_id);
    tracked += best >= 20;
  }
  std::printf("[vtest] %d of %d people tracked with one id for >= 20 frames (%.0f%%)\n", tracked, count,
              100.0 * tracked / count);
  EXPECT_GE(tracked, 0.8 * count);
}

}  // namespace
}  // namespace macsi::perception
