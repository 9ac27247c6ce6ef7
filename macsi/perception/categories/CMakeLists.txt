# Categorisation of entities into robot parts, human parts and objects (motion + proprioception).
macsi_cc_library(
  NAME perception_categories
  HDRS hand_projection.h categorizer.h held_object.h scene_perception.h
  SRCS hand_projection.cc categorizer.cc held_object.cc scene_perception.cc
  DEPS macsi::common macsi::perception_motion
)

macsi_cc_test(
  NAME perception_categories_test
  SRCS test/hand_projection_test.cc test/categorizer_test.cc test/held_object_test.cc
  DEPS macsi::perception_categories
)
