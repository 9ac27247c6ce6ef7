# Perception I: workspace, proto-objects from motion and depth, entity tracking, sources.
macsi_cc_library(
  NAME perception_motion
  HDRS config_io.h plane_fit.h workspace.h depth_geometry.h feature_tracker.h motion_grouping.h
       static_segmenter.h synthetic_scene.h scene_entities.h appearance_reidentifier.h
       entity_tracker.h motion_pipeline.h frame_sources.h
  SRCS plane_fit.cc workspace.cc depth_geometry.cc feature_tracker.cc motion_grouping.cc
       static_segmenter.cc synthetic_scene.cc scene_entities.cc entity_tracker.cc
       motion_pipeline.cc frame_sources.cc
  DEPS macsi::common macsi::opencv
)

if(MACSI_BUILD_TESTS)
  add_library(macsi_perception_motion_testing STATIC test/visp_dataset.cc test/visp_dataset.h)
  target_link_libraries(macsi_perception_motion_testing PUBLIC macsi::perception_motion)
  target_compile_definitions(macsi_perception_motion_testing PRIVATE
    MACSI_MOTION_TESTDATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/testdata")
  target_compile_options(macsi_perception_motion_testing PRIVATE ${MACSI_WARNINGS})
endif()

macsi_cc_test(
  NAME perception_motion_test
  SRCS test/plane_fit_test.cc test/static_segmenter_test.cc test/feature_tracker_test.cc
       test/motion_pipeline_test.cc test/scene_entities_test.cc test/frame_sources_test.cc
  DEPS macsi::perception_motion macsi_perception_motion_testing
)
