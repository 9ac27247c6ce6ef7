#include "macsi/perception/appearance/appearance_config.h"

#include <gtest/gtest.h>

#include "macsi/common/error.h"

namespace macsi::appearance {
namespace {

TEST(AppearanceConfigTest, DefaultsAreValid) { EXPECT_NO_THROW(AppearanceConfig{}.Validate()); }

TEST(AppearanceConfigTest, YamlRoundTripKeepsEveryField) {
  AppearanceConfig c;
  c.keypoints.type = KeypointType::kOrb;
  c.dictionary.sift_word_radius = 0.37;
  c.mid.angle_bins = 6;
  c.recognition.colour_weight = 0.25;
  c.seed = 1234567890123ull;
  const std::string yaml = AppearanceConfigToYaml(c);
  YamlReader r(LoadYamlString(yaml, "t.yaml"), "t.yaml");
  const AppearanceConfig back = ReadAppearanceConfig(r);
  EXPECT_EQ(AppearanceConfigToYaml(back), yaml);
  EXPECT_EQ(back.keypoints.type, KeypointType::kOrb);
  EXPECT_EQ(back.seed, 1234567890123ull);
  EXPECT_DOUBLE_EQ(back.dictionary.sift_word_radius, 0.37);
}

TEST(AppearanceConfigTest, UnknownKeyNamesIt) {
  YamlReader r(LoadYamlString("mid: {angle_binz: 3}\n", "t.yaml"), "t.yaml");
  try {
    ReadAppearanceConfig(r);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("angle_binz"), std::string::npos) << e.what();
  }
}

TEST(AppearanceConfigTest, BadValuesAreRejected) {
  YamlReader r1(LoadYamlString("keypoints: {type: surf}\n", "t.yaml"), "t.yaml");
  EXPECT_THROW(ReadAppearanceConfig(r1), Error);
  YamlReader r2(LoadYamlString("dictionary: {sift_word_radius: -1}\n", "t.yaml"), "t.yaml");
  EXPECT_THROW(ReadAppearanceConfig(r2), Error);
  AppearanceConfig c;
  c.mid.triple_neighbours = c.mid.keypoint_neighbours + 1;
  EXPECT_THROW(c.Validate(), Error);
}

}  // namespace
}  // namespace macsi::appearance
