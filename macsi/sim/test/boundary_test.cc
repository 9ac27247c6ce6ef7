// The learning loop never sees simulator ground truth: perception, curiosity, action and memory
// include nothing from the simulator; the experiment loop and the robot body interface include
// neither ground truth, the caregiver's world query, nor raw MuJoCo state. (Linking is checked
// at configure time by macsi_forbid_links in the top-level CMakeLists.txt.)
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

fs::path SourceRoot() {
  const char* env = std::getenv("MACSI_SOURCE_DIR");
  return env ? fs::path(env) : fs::path(MACSI_SOURCE_DIR_DEFAULT);
}

struct Rule {
  std::string folder;                  // under macsi/
  std::vector<std::string> forbidden;  // include path fragments
  std::string allowed_file_regex;      // files exempt from the rule
};

std::vector<std::string> Violations(const Rule& rule) {
  std::vector<std::string> out;
  const fs::path dir = SourceRoot() / "macsi" / rule.folder;
  if (!fs::exists(dir)) return out;
  const std::regex include_re(R"(^\s*#\s*include\s*[<"]([^">]+)[">])");
  const std::regex allowed(rule.allowed_file_regex.empty() ? "^$" : rule.allowed_file_regex);
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string ext = e.path().extension();
    if (ext != ".h" && ext != ".cc") continue;
    const std::string rel = fs::relative(e.path(), SourceRoot() / "macsi").string();
    if (rel.find("/test/") != std::string::npos) continue;  // tests may read ground truth
    if (std::regex_search(rel, allowed)) continue;
    std::ifstream in(e.path());
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      std::smatch m;
      if (!std::regex_search(line, m, include_re)) continue;
      for (const std::string& f : rule.forbidden)
        if (m[1].str().find(f) != std::string::npos) out.push_back(rel + ":" + std::to_string(n) + ": " + line);
    }
  }
  return out;
}

const std::vector<std::string> kAllSim = {"macsi/sim/", "mujoco/"};
const std::vector<std::string> kGroundTruth = {"macsi/sim/ground_truth", "macsi/sim/world_query",
                                               "macsi/sim/internal/", "mujoco/"};

TEST(BoundaryTest, CoreModulesIncludeNothingFromTheSimulator) {
  ASSERT_TRUE(fs::exists(SourceRoot() / "macsi")) << "run from the source root or set MACSI_SOURCE_DIR";
  for (const char* folder : {"perception", "curiosity", "action", "memory", "common"}) {
    const auto v = Violations({folder, kAllSim, ""});
    EXPECT_TRUE(v.empty()) << folder << ":\n" << ::testing::PrintToString(v);
  }
}

TEST(BoundaryTest, ExperimentLoopAndBodyInterfaceDoNotSeeGroundTruth) {
  // the evaluation code is the one consumer of ground truth besides tests
  auto v = Violations({"experiments", kGroundTruth, "^experiments/evaluation"});
  EXPECT_TRUE(v.empty()) << ::testing::PrintToString(v);
  // the MuJoCo implementation of the body interface drives the simulated robot's joints
  v = Violations({"body", kGroundTruth, "^body/mujoco_"});
  EXPECT_TRUE(v.empty()) << ::testing::PrintToString(v);
}

TEST(BoundaryTest, TheRuleCanFail) {
  // the sim itself includes mujoco: the scanner finds it
  EXPECT_FALSE(Violations({"sim", {"mujoco/"}, ""}).empty());
}

}  // namespace
