# Experiments: the composition roots.
#   macsi_experiments             shared run infrastructure (progress, worker processes)
#   macsi_experiments_evaluation  scoring (metrics, evaluation database, ground-truth checks):
#                                 the only consumer of simulator ground truth besides tests
#   macsi_experiments_loop        the experiment loops, wiring the modules in-process
macsi_cc_library(
  NAME experiments
  HDRS progress.h parallel.h
  SRCS progress.cc parallel.cc
  DEPS macsi::common
)

macsi_cc_library(
  NAME experiments_evaluation
  HDRS evaluation/metrics.h
  SRCS evaluation/metrics.cc
  DEPS macsi::common
)

macsi_cc_test(
  NAME experiments_test
  SRCS test/metrics_test.cc
  DEPS macsi::experiments macsi::experiments_evaluation
)
