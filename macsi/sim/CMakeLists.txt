# The simulated world. Three targets:
#   macsi_sim               world, scene, catalogue, cameras (what any composition root may use)
#   macsi_sim_world_query   the caregiver's view of where objects are (sim/ and caregiver/ only)
#   macsi_sim_ground_truth  true poses and segmentation (evaluation and tests only)
find_package(tinyxml2 REQUIRED)

macsi_cc_library(
  NAME sim
  HDRS catalogue.h scene.h world.h depth_noise.h robot_description.h camera_source.h
       internal/mujoco_access.h internal/offscreen_renderer.h
  SRCS catalogue.cc scene.cc world.cc depth_noise.cc camera_source.cc internal/offscreen_renderer.cc
  DEPS macsi::common mujoco::mujoco
  PRIVATE_DEPS tinyxml2::tinyxml2 PkgConfig::OSMESA
)
target_compile_definitions(macsi_sim PRIVATE
  MACSI_DEFAULT_ASSET_DIR="${CMAKE_CURRENT_SOURCE_DIR}/assets"
  MACSI_DEFAULT_SHARED_DATA="${MACSI_SHARED_DATA}")

macsi_cc_benchmark(
  NAME sim_benchmark
  SRCS sim_benchmark.cc
  DEPS macsi::sim
)

macsi_cc_library(
  NAME sim_world_query
  HDRS world_query.h
  SRCS world_query.cc
  DEPS macsi::sim
)

# The caregiver's hand: minimum-jerk motion of the mocap hand and the contact-gated grasp
# (sim/ and caregiver/ only, like the world query).
macsi_cc_library(
  NAME sim_caregiver_hand
  HDRS caregiver_hand.h
  SRCS caregiver_hand.cc
  DEPS macsi::sim
)

macsi_cc_library(
  NAME sim_ground_truth
  HDRS ground_truth.h
  SRCS ground_truth.cc
  DEPS macsi::sim
)

macsi_cc_test(
  NAME sim_test
  SRCS test/world_test.cc test/scene_test.cc test/physics_test.cc test/depth_noise_test.cc
       test/boundary_test.cc
  DEPS macsi::sim macsi::sim_ground_truth macsi::sim_world_query
)
