# The robot's action interface (paper §II-C): requests and outcomes, chains as data with
# parameter expressions, the executor with its reflexes, speech, and the camera calibration
# routine. Depends only on the body interface: no simulator.
macsi_cc_library(
  NAME action
  HDRS action.h expression.h chain.h executor.h speech.h calibration.h
  SRCS action.cc expression.cc chain.cc default_chains.cc executor.cc speech.cc calibration.cc
  DEPS macsi::body macsi::common
)

macsi_cc_test(
  NAME action_test
  SRCS test/expression_test.cc test/chain_test.cc test/executor_test.cc test/calibration_test.cc
  DEPS macsi::action macsi::body_mujoco macsi::sim_ground_truth
  TIMEOUT 400
)
