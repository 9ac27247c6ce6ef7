# The robot body: the interface the action layer drives (macsi_body, no simulator) and its
# implementation on the simulated humanoid (macsi_body_mujoco, the only file names here allowed
# to include the simulator's internals: mujoco_*).
macsi_cc_library(
  NAME body
  HDRS robot_body.h
  SRCS robot_body.cc
  DEPS macsi::common
)

macsi_cc_library(
  NAME body_mujoco
  HDRS mujoco_body.h
  SRCS mujoco_body.cc
  DEPS macsi::body macsi::sim
)

macsi_cc_test(
  NAME body_test
  SRCS test/robot_body_test.cc test/mujoco_body_test.cc
  DEPS macsi::body_mujoco macsi::sim_ground_truth
  TIMEOUT 300
)
