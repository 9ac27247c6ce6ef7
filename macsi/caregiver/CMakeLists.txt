# The simulated caregiver (good and bad teacher) and the evaluation database of experiment
# III-B. She sees the table through the world query and acts through her hand; both are private
# dependencies, so that the experiment loop linking this target sees neither.
macsi_cc_library(
  NAME caregiver
  HDRS caregiver.h evaluation_database.h
  SRCS caregiver.cc evaluation_database.cc
  DEPS macsi::common macsi::sim
  PRIVATE_DEPS macsi::sim_world_query macsi::sim_caregiver_hand
)

macsi_cc_test(
  NAME caregiver_test
  SRCS test/caregiver_hand_test.cc test/caregiver_test.cc test/evaluation_database_test.cc
  DEPS macsi::caregiver macsi::sim_caregiver_hand macsi::sim_world_query macsi::sim_ground_truth
  TIMEOUT 900
)
