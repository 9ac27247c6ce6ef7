// The simulated body: sensing and control.
#include <gtest/gtest.h>

#include "macsi/body/mujoco_body.h"

namespace macsi::body {
namespace {

TEST(MujocoBodyTest, Placeholder) { SUCCEED(); }

}  // namespace
}  // namespace macsi::body
