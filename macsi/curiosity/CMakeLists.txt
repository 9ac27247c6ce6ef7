# Curiosity: competence, interest, SGIM-ACTS and the random baseline over generic tasks and
# strategies (see README.md). Headless: no images, no simulator.
macsi_cc_library(
  NAME curiosity
  HDRS competence.h interest.h parameter_space.h curiosity_config.h learner.h
  SRCS competence.cc interest.cc parameter_space.cc curiosity_config.cc learner.cc
  DEPS macsi::common nlohmann_json::nlohmann_json
)

macsi_cc_test(
  NAME curiosity_test
  SRCS test/competence_test.cc test/interest_test.cc test/parameter_space_test.cc
       test/curiosity_config_test.cc test/learner_test.cc test/rng_state_test.cc
  DEPS macsi::curiosity
)
