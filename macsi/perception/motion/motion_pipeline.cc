#include "macsi/perception/motion/motion_pipeline.h"

#include <chrono>

#include <opencv2/imgproc.hpp>

#include "macsi/perception/motion/depth_geometry.h"

namespace macsi::perception {

namespace {
using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
}  // namespace

MotionPipeline::MotionPipeline(const MotionPipelineConfig& config, const AppearanceReidentifier* appearance)
    : config_(config),
      workspace_(config.workspace),
      features_(config.features),
      dense_(config.motion),
      entities_(config.entities, appearance) {}

SceneEntities MotionPipeline::Process(const RgbdFrame& frame) {
  MACSI_CHECK(frame.bgr.type() == CV_8UC3 && !frame.bgr.empty(), "frames need a CV_8UC3 colour image");
  const auto t0 = Clock::now();
  ++frames_;
  TrackingContext ctx;
  ctx.frame = &frame;
  ctx.dt_s = frames_ > 1 && frame.time_s > last_time_s_ ? frame.time_s - last_time_s_ : 1.0 / 30;
  last_time_s_ = frame.time_s;

  // the workspace: table plane and what is near or above it
  workspace_.Update(frame);
  ctx.depth = workspace_.depth();
  ctx.workspace = workspace_.mask();
  if (workspace_.table()) ctx.height = workspace_.height();
  if (!ctx.depth.empty())
    ctx.depth_edges = DepthDiscontinuities(ctx.depth, config_.moving_depth_edge_m, config_.moving_depth_edge_rel);
  const auto t1 = Clock::now();

  // features follow the image; dense flow says where things move
  cv::Mat gray;
  cv::cvtColor(frame.bgr, gray, cv::COLOR_BGR2GRAY);
  features_.Track(gray);
  const auto t2 = Clock::now();
  dense_.Update(gray, ctx.workspace);
  ctx.moving = dense_.moving_mask();
  const auto t3 = Clock::now();

  // coherent motion groups (none while the camera itself moves)
  const bool camera_moving = dense_.moving_share() > config_.motion.camera_motion_share;
  std::vector<MotionCluster> clusters;
  if (camera_moving) {
    workspace_.Invalidate();
    for (FeatureTrack& t : features_.tracks()) {
      t.moving = false;
      t.cluster = -1;
    }
  } else {
    clusters = GroupMovingTracks(&features_.tracks(), ctx.moving, ctx.depth, config_.motion);
  }
  const auto t4 = Clock::now();
  entities_.UpdateFromMotion(ctx, &features_.tracks(), clusters);
  const auto t5 = Clock::now();

  // how long each pixel has been still (moving entities count as moving)
  if (still_age_.size() != frame.bgr.size()) still_age_ = cv::Mat(frame.bgr.size(), CV_8U, cv::Scalar(255));
  cv::add(still_age_, cv::Scalar(1), still_age_);
  still_age_.setTo(0, ctx.moving);

  // static proto-objects when the scene is immobile, and now and then where nothing moves
  const bool anything_moves = !clusters.empty() || dense_.moving_share() > 0.002;
  still_count_ = anything_moves ? 0 : still_count_ + 1;
  bool ran_static = false;
  if (!ctx.depth.empty() && workspace_.table() && !camera_moving) {
    const bool became_still = still_count_ == std::max(config_.still_frames, config_.static_min_still_frames);
    const bool periodic = config_.static_period_frames > 0 && frames_ % config_.static_period_frames == 0;
    if (became_still || periodic || frames_ == 1) {
      cv::Mat recent = still_age_ < config_.static_min_still_frames;
      cv::Mat region;
      cv::dilate(recent, region, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(21, 21)));
      region = ~region;
      const std::vector<StaticSegment> segments =
          SegmentStaticScene(frame.bgr, frame.depth, frame.camera.intrinsics, workspace_.table()->plane,
                             config_.static_segments, region);
      entities_.UpdateFromStatic(ctx, &features_.tracks(), segments, region);
      ran_static = true;
    }
  }
  const auto t6 = Clock::now();

  SceneEntities scene = entities_.Finish(ctx, features_.tracks());
  scene.table = workspace_.table();
  scene.table_robot = workspace_.TableInRobot(frame.camera);
  scene.scene_still = still_count_ >= config_.still_frames;
  scene.camera_moving = camera_moving;
  scene.static_segmentation = ran_static;
  const auto t7 = Clock::now();

  // new features where things move and on entities short of them
  if (!camera_moving) {
    cv::Mat seed;
    cv::dilate(ctx.moving, seed, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
    for (int id : entities_.EntitiesNeedingFeatures(config_.entity_min_features)) {
      const SceneEntity* e = scene.Find(id);
      if (!e || !e->visible) continue;
      const cv::Rect r = e->box & cv::Rect(0, 0, seed.cols, seed.rows);
      if (r.area()) seed(r) |= e->mask(r - e->box.tl());
    }
    // a feature seeded on a moving entity belongs to it only once it moves with it (the moving
    // region also covers background); on still entities it belongs to them at once
    cv::Mat owners = entities_.seed_owner_map().clone();
    for (const SceneEntity& e : scene.entities) {
      if (!e.moving || !e.visible) continue;
      const cv::Rect r = e.box & cv::Rect(0, 0, owners.cols, owners.rows);
      if (r.area()) owners(r).setTo(0, e.mask(r - e.box.tl()));
    }
    features_.Seed(seed, owners, config_.max_new_features);
  }
  const auto t8 = Clock::now();

  times_.workspace = Ms(t0, t1);
  times_.features = Ms(t1, t2);
  times_.flow = Ms(t2, t3);
  times_.grouping = Ms(t3, t4);
  times_.entities = Ms(t4, t5) + Ms(t6, t7);
  times_.static_segmentation = Ms(t5, t6);
  times_.seeding = Ms(t7, t8);
  times_.total = Ms(t0, t8);
  return scene;
}

}  // namespace macsi::perception
