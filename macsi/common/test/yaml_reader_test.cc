#include "macsi/common/yaml_reader.h"

#include <gtest/gtest.h>

namespace macsi {
namespace {

TEST(YamlReaderTest, ReadsKnownKeysAndRejectsUnknown) {
  YamlReader r(LoadYamlString("seed: 3\nname: x\nspeed: 1.5\n", "t.yaml"), "t.yaml");
  int seed = 0;
  std::string name;
  r.Read("seed", &seed);
  r.Read("name", &name);
  EXPECT_EQ(seed, 3);
  EXPECT_EQ(name, "x");
  try {
    r.Finish();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'speed'"), std::string::npos) << e.what();
  }
}

TEST(YamlReaderTest, BadValueNamesKeyAndExpectation) {
  YamlReader r(LoadYamlString("seed: abc\n", "t.yaml"), "t.yaml");
  int seed = 0;
  try {
    r.Read("seed", &seed);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'seed'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("integer"), std::string::npos);
  }
}

TEST(YamlReaderTest, SyntaxErrorHasLineNumber) {
  try {
    LoadYamlString("a: [1, 2\nb: 3\n", "bad.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("malformed YAML"), std::string::npos);
  }
}

TEST(YamlReaderTest, MissingRequiredKey) {
  YamlReader r(LoadYamlString("a: 1\n", "t.yaml"), "t.yaml");
  int b = 0;
  EXPECT_THROW(r.Require("b", &b), Error);
}

}  // namespace
}  // namespace macsi
