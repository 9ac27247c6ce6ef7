// Chains as data: parsing, validation and the built-in library.
#include <gtest/gtest.h>

#include "macsi/action/chain.h"
#include "macsi/common/error.h"

namespace macsi::action {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    ChainLibrary lib = ChainLibrary::FromYaml(yaml, "test.yaml");
    lib.Validate();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ChainLibraryTest, BuiltinChainsCoverThePapersActions) {
  const ChainLibrary lib = ChainLibrary::Builtin();
  for (const char* name : {"speak", "look", "reach", "grasp", "release", "home", "take", "lift", "rotate", "push_left",
                           "push_right", "put_on", "throw", "observe", "give", "reflex_contact", "reflex_object_lost",
                           "reflex_out_of_reach", "reflex_grasp_failed"})
    EXPECT_TRUE(lib.Has(name)) << name;
  lib.Validate();
  // throw includes pick and lift_hand: their parameters are throw's too
  std::set<std::string> params;
  for (const auto& [p, e] : lib.AllParams("throw")) params.insert(p);
  for (const char* p : {"drop_height", "approach_height", "yaw", "height", "object_top"}) EXPECT_TRUE(params.count(p)) << p;
}

TEST(ChainLibraryTest, ANewChainFromExistingStepsParses) {
  const ChainLibrary lib = ChainLibrary::FromYaml(R"yaml(
chains:
  - name: tap
    doc: touch the object from above and come back up
    params: {above: 0.08}
    let:
      - top: "vec(target.x, target.y, target.z + above)"
    steps:
      - {do: open, aperture: 0}
      - {do: reach, at: top}
      - {do: reach, at: target, until: contact, speed: 0.1}
      - {do: reach, at: top, orientation: keep}
)yaml",
                                                  "tap.yaml");
  const ChainSpec& tap = lib.Get("tap");
  ASSERT_EQ(tap.steps.size(), 4u);
  EXPECT_EQ(tap.steps[2].kind, "reach");
  EXPECT_EQ(tap.steps[2].words.at("until"), "contact");
  EXPECT_EQ(tap.let.at(0).first, "top");
}

TEST(ChainLibraryTest, MalformedChainsAreErrorsWithContext) {
  EXPECT_NE(ErrorOf("chains:\n  - name: a\n    steps:\n      - {do: fly}\n").find("unknown step 'fly'"), std::string::npos);
  EXPECT_NE(ErrorOf("chains:\n  - name: a\n    steps:\n      - {do: reach, at: target, spin: 2}\n").find("no argument 'spin'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("chains:\n  - name: a\n    steps:\n      - {do: reach, at: target, orientation: sideways}\n")
                .find("unknown value 'sideways'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("chains:\n  - name: a\n    steps:\n      - {chain: b}\n").find("unknown chain 'b'"), std::string::npos);
  EXPECT_NE(ErrorOf("chains:\n  - name: a\n    steps:\n      - {chain: b}\n  - name: b\n    steps:\n      - {chain: a}\n")
                .find("includes itself"),
            std::string::npos);
  EXPECT_NE(ErrorOf("chains:\n  - name: a\n    steps: []\n").find("non-empty"), std::string::npos);
  EXPECT_NE(ErrorOf("chains:\n  - name: a\n    colour: red\n    steps:\n      - {do: home}\n").find("unknown key 'colour'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("chains:\n  - name: a\n    steps:\n      - {do: reach, at: \"vec(1,\"}\n").find("test.yaml: chain 'a'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("chains:\n  - name: a\n    params: {h: 1}\n    steps:\n      - {do: home}\n"
                    "  - name: b\n    steps:\n      - {chain: a, with: {g: 2}}\n")
                .find("has no parameter 'g'"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("chains:\n  - name: a\n    steps:\n      - {do: home}\n"), "");
}

TEST(ChainLibraryTest, UnknownActionListsTheKnownOnes) {
  const ChainLibrary lib = ChainLibrary::Builtin();
  try {
    lib.Get("juggle");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("push_left"), std::string::npos);
  }
}

}  // namespace
}  // namespace macsi::action
