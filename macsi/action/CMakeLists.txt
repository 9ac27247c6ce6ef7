# The robot's action interface (paper §II-C): requests and outcomes, chains as data with
# parameter expressions, the executor with its reflexes, speech, and the camera calibration
# routine. Depends only on the body interface: no simulator.
macsi_cc_library(
  NAME action
  HDRS action.h expression.h chain.h executor.h speech.h
  SRCS action.cc expression.cc chain.cc default_chains.cc executor.cc speech.cc
  DEPS macsi::body macsi::common
)
