#include "macsi/sim/scene.h"

#include <gtest/gtest.h>

#include "macsi/common/error.h"
#include "macsi/sim/test/test_util.h"

namespace macsi::sim {
namespace {

using testing::Toys;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SceneTest, ParsesObjectsSidesAndCamera) {
  SceneSpec s = ParseSceneYaml(
      "seed: 4\nobjects:\n  - {id: red_bear, position: [0.35, 0.05], yaw_deg: 90, side: on_front}\n"
      "  - {id: cubes}\ncamera: {width: 320, height: 240, noise: false}\n",
      "s.yaml");
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.seed, 4u);
  EXPECT_NEAR(s.objects[0].yaw_rad, M_PI / 2, 1e-12);
  EXPECT_FALSE(s.objects[1].position.has_value());
  EXPECT_EQ(s.camera.width, 320);
  EXPECT_FALSE(s.camera.noise);
  s.Validate(Toys());
  SceneSpec back = ParseSceneYaml(SceneToYaml(s), "roundtrip");
  EXPECT_EQ(back.objects[0].side, "on_front");
  EXPECT_NEAR(back.objects[0].position->x(), 0.35, 1e-12);
}

TEST(SceneTest, UnknownObjectIsAClearError) {
  SceneSpec s = ParseSceneYaml("objects:\n  - {id: red_beer, position: [0.35, 0]}\n", "s.yaml");
  const std::string e = ErrorOf([&] { s.Validate(Toys()); });
  EXPECT_NE(e.find("unknown object 'red_beer'"), std::string::npos) << e;
  EXPECT_NE(e.find("red_bear"), std::string::npos) << "lists the known ids: " << e;
}

TEST(SceneTest, UnknownKeyAndSideAreErrors) {
  EXPECT_NE(ErrorOf([] { ParseSceneYaml("objects:\n  - {id: red_bear, colour: blue}\n", "s.yaml"); })
                .find("unknown key 'colour'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseSceneYaml("sed: 3\n", "s.yaml"); }).find("unknown key 'sed'"), std::string::npos);
  SceneSpec s = ParseSceneYaml("objects:\n  - {id: red_bear, position: [0.35, 0], side: upside}\n", "s.yaml");
  EXPECT_NE(ErrorOf([&] { s.Validate(Toys()); }).find("no resting side 'upside'"), std::string::npos);
}

TEST(SceneTest, MalformedYamlNamesFileAndLine) {
  const std::string e = ErrorOf([] { ParseSceneYaml("objects:\n  - {id: red_bear\n", "bad.yaml"); });
  EXPECT_NE(e.find("bad.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed YAML"), std::string::npos) << e;
}

TEST(SceneTest, ObjectInsideAnotherIsRejected) {
  SceneSpec s = ParseSceneYaml(
      "objects:\n  - {id: red_bear, position: [0.4, 0.0]}\n  - {id: cubes, position: [0.42, 0.02]}\n", "s.yaml");
  const std::string e = ErrorOf([&] { s.Validate(Toys()); });
  EXPECT_NE(e.find("'cubes'"), std::string::npos) << e;
  EXPECT_NE(e.find("inside object 'red_bear'"), std::string::npos) << e;
}

TEST(SceneTest, OffTableIsRejected) {
  SceneSpec s = ParseSceneYaml("objects:\n  - {id: blue_ball, position: [1.5, 0.0]}\n", "s.yaml");
  EXPECT_NE(ErrorOf([&] { s.Validate(Toys()); }).find("off the table"), std::string::npos);
}

TEST(SceneTest, TableSceneOfTheFiveObjectsIsValid) {
  SceneSpec s = MakeTableScene(ExperimentIIIBObjects(), Toys(), 3, true);
  EXPECT_EQ(s.objects.size(), 5u);
  EXPECT_NO_THROW(s.Validate(Toys()));
  SceneSpec all = MakeTableScene(Toys().ids(), Toys(), 3, false);
  EXPECT_NO_THROW(all.Validate(Toys()));
}

}  // namespace
}  // namespace macsi::sim
