#include "macsi/perception/categories/categorizer.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "macsi/perception/categories/hand_projection.h"

namespace macsi::perception {

double EntityEvidence::Correlation(Arm hand, bool all) const {
  const int h = static_cast<int>(hand);
  const double denom = all ? std::sqrt(all_ee[h] * all_hh[h]) : std::sqrt(sum_ee[h] * sum_hh[h]);
  return denom > 1e-9 ? (all ? all_eh[h] : sum_eh[h]) / denom : 0;
}

std::optional<double> EntityEvidence::MutualInformation(Arm hand, bool all) const {
  const int h = static_cast<int>(hand);
  const auto& joint = all ? all_joint : this->joint;
  double total = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) total += joint[h][a][b];
  if (total <= 0) return std::nullopt;
  double pe[2] = {0, 0}, ph[2] = {0, 0};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      pe[a] += joint[h][a][b] / total;
      ph[b] += joint[h][a][b] / total;
    }
  double mi = 0, he = 0, hh = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const double p = joint[h][a][b] / total;
      if (p > 0) mi += p * std::log(p / (pe[a] * ph[b]));
    }
  for (int a = 0; a < 2; ++a) {
    if (pe[a] > 0) he -= pe[a] * std::log(pe[a]);
    if (ph[a] > 0) hh -= ph[a] * std::log(ph[a]);
  }
  const double hmin = std::min(he, hh);
  if (hmin <= 0.1) return std::nullopt;
  return std::clamp(mi / hmin, 0.0, 1.0);
}

namespace {

// Whether an entity's mask comes within radius_m of a projected hand, at about its depth.
bool AtHand(const SceneEntity& e, const ProjectedHand& hand, const CameraModel& camera, double radius_m,
            double depth_m) {
  if (!hand.in_image || e.mask.empty() || !e.centroid_camera) return false;
  if (std::abs(e.centroid_camera->z() - hand.depth_m) > depth_m) return false;
  const double r = camera.intrinsics.fx * radius_m / std::max(hand.depth_m, 0.05);
  const int u0 = static_cast<int>(std::floor(hand.pixel.x() - r)), u1 = static_cast<int>(std::ceil(hand.pixel.x() + r));
  const int v0 = static_cast<int>(std::floor(hand.pixel.y() - r)), v1 = static_cast<int>(std::ceil(hand.pixel.y() + r));
  const cv::Rect window = cv::Rect(cv::Point(u0, v0), cv::Point(u1 + 1, v1 + 1)) & e.box;
  for (int v = window.y; v < window.br().y; ++v) {
    const uint8_t* m = e.mask.ptr<uint8_t>(v - e.box.y);
    for (int u = window.x; u < window.br().x; ++u) {
      if (!m[u - e.box.x]) continue;
      const double du = u - hand.pixel.x(), dv = v - hand.pixel.y();
      if (du * du + dv * dv <= r * r) return true;
    }
  }
  return false;
}

// One hand's evidence for one frame: the decayed sums behind the velocity correlation (entity x
// hand, entity x entity, hand x hand; the squares get a floor of a tenth of the moving speed's, so
// that noise is not correlation) and the decayed durations of the joint moving states
// [entity moves][hand moves]. Without the hand's projection only the decay applies.
void Accumulate(const std::optional<ProjectedHand>& hand, const Vec2& ve, bool moves, double decay, double dt,
                double v2, double* eh, double* ee, double* hh, double (*joint)[2]) {
  *eh *= decay;
  *ee *= decay;
  *hh *= decay;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) joint[a][b] *= decay;
  if (!hand) return;
  const Vec2 vh = hand->velocity_px_s;
  *eh += ve.dot(vh) * dt;
  *ee += (ve.squaredNorm() + 0.1 * v2) * dt;
  *hh += (vh.squaredNorm() + 0.1 * v2) * dt;
  joint[moves][vh.squaredNorm() > v2] += dt;
}

}  // namespace

Categorizer::Categorizer(const CategorizerConfig& config) : config_(config) {}

const EntityEvidence* Categorizer::Evidence(int id) const {
  auto it = evidence_.find(id);
  return it == evidence_.end() ? nullptr : &it->second;
}

void Categorizer::Decide(EntityEvidence* ev) const {
  // the hand whose motion the entity follows best; the mutual information of the moving states
  // must agree when it is defined
  double corr = 0;
  std::optional<double> mi;
  for (Arm arm : {Arm::kLeft, Arm::kRight}) {
    const double c = ev->Correlation(arm);
    if (c > corr) {
      corr = c;
      mi = ev->MutualInformation(arm);
    }
  }
  const bool follows = corr >= config_.robot_correlation && (!mi || *mi >= config_.robot_mutual_information);
  // the same over every frame, for an entity that moved only connected: a piece of the robot's
  // arm, unless it stood still while that hand moved (an object the hand came to take)
  double corr_all = 0;
  std::optional<double> mi_all;
  int best_all = 0;
  for (Arm arm : {Arm::kLeft, Arm::kRight}) {
    const double c = ev->Correlation(arm, true);
    if (c > corr_all) {
      corr_all = c;
      mi_all = ev->MutualInformation(arm, true);
      best_all = static_cast<int>(arm);
    }
  }
  const bool arm_piece = ev->moved_connected_s >= config_.min_self_motion_s && corr_all >= config_.robot_correlation &&
                         mi_all && *mi_all >= config_.robot_mutual_information &&
                         ev->still_while_hand_moves_s[best_all] <=
                             config_.max_still_while_hand_moves * ev->hand_moves_s[best_all];
  const bool at_hand = ev->at_hand_s >= config_.min_at_hand_s && ev->at_hand_s >= config_.at_hand_share * ev->alone_s;
  if (at_hand) {
    ev->category = EntityCategory::kRobotPart;
    ev->confidence = std::clamp(ev->at_hand_s / (ev->alone_s + 1e-9), 0.0, 1.0);
  } else if (ev->self_motion_s < config_.min_self_motion_s && arm_piece) {
    ev->category = EntityCategory::kRobotPart;
    ev->confidence = std::min(1.0, 0.5 * (corr_all + *mi_all));
  } else if (ev->self_motion_s >= config_.min_self_motion_s ||
             (ev->born_moving && ev->self_motion_s >= config_.min_self_motion_born_moving_s)) {
    // moved only while the robot moved, and roughly with one of its hands
    const bool with_robot_only = ev->self_motion_joints_known_s >= 0.8 * ev->self_motion_s &&
                                 ev->self_motion_robot_still_s <= config_.max_motion_robot_still * ev->self_motion_joints_known_s &&
                                 corr >= config_.joint_robot_correlation;
    if (follows || with_robot_only) {
      ev->category = EntityCategory::kRobotPart;
      ev->confidence = std::min(1.0, mi ? 0.5 * (corr + *mi) : corr);
    } else {
      ev->category = EntityCategory::kHumanPart;
      ev->confidence = std::clamp(1.0 - corr, 0.0, 1.0);
    }
  } else if (ev->still_alone_s >= config_.min_still_s) {
    ev->category = EntityCategory::kObject;
    ev->confidence = std::clamp(ev->still_alone_s / (ev->still_alone_s + ev->self_motion_s + 1e-9), 0.0, 1.0);
  } else {
    ev->category = EntityCategory::kUnknown;
    ev->confidence = 0;
  }
}

void Categorizer::Update(SceneEntities* scene, const Proprioception* proprioception, const CameraModel& camera) {
  const double now = scene->time_s;
  double dt = last_time_s_ && now > *last_time_s_ ? now - *last_time_s_ : 1.0 / 30;
  dt = std::min(dt, 0.5);
  last_time_s_ = now;
  const double decay = std::pow(0.5, dt / config_.half_life_s);
  std::array<std::optional<ProjectedHand>, 2> hands;
  if (proprioception) hands = ProjectHands(*proprioception, camera);
  const double v2 = config_.moving_speed_px_s * config_.moving_speed_px_s;
  // whether every joint of the robot is still (unknown without joint velocities)
  std::optional<bool> robot_still;
  if (proprioception && !proprioception->qd.empty()) {
    robot_still = true;
    for (double qd : proprioception->qd) *robot_still = *robot_still && std::abs(qd) < config_.robot_still_joint_speed;
  }

  std::set<int> present, moving;
  for (const SceneEntity& e : scene->entities)
    if (e.moving) moving.insert(e.id);
  for (SceneEntity& e : scene->entities) {
    present.insert(e.id);
    EntityEvidence& ev = evidence_[e.id];
    // connected = moving together with a partner now (a held connection to a still partner does
    // not explain this entity's motion)
    bool connected = false;
    for (int other : e.connected_to) connected |= moving.count(other) > 0;
    connected &= e.moving;
    if (connected) ev.last_connected_s = now;
    if (e.visible && !scene->camera_moving) {
      const Vec2 ve = e.moving ? e.image_velocity_px_s : Vec2::Zero();
      const bool moves = e.moving && ve.squaredNorm() > v2;
      if (!ev.seen) ev.born_moving = e.moving && !connected;
      ev.seen = true;
      for (int h = 0; h < 2; ++h) {
        Accumulate(hands[h], ve, moves, decay, dt, v2, &ev.all_eh[h], &ev.all_ee[h], &ev.all_hh[h], ev.all_joint[h]);
        if (!hands[h]) continue;
        const bool hand_moves = hands[h]->velocity_px_s.squaredNorm() > v2;
        if (hand_moves && hands[h]->in_image) {
          ev.hand_moves_s[h] += dt;
          if (!connected && !moves) ev.still_while_hand_moves_s[h] += dt;
        }
      }
      bool near = false;
      if (!connected) {
        ev.alone_s += dt;
        for (int h = 0; h < 2; ++h)
          near = near || (hands[h] && AtHand(e, *hands[h], camera, config_.hand_radius_m, config_.hand_depth_m));
        if (near) ev.at_hand_s += dt;
      }
      // an entity that stood still and now moves at a robot hand moves with it (an object the
      // hand carries, when the tracker sees no connection between their entities): not motion of
      // its own
      const bool carried = near && moves && ev.still_alone_s >= config_.min_still_s;
      if (carried) ev.last_connected_s = now;
      if (connected || carried) {
        if (moves) ev.moved_connected_s += dt;
      } else {
        const bool grace = now - ev.last_connected_s < config_.post_contact_grace_s;
        if (moves && !grace) {
          ev.self_motion_s += dt;
          if (robot_still) {
            ev.self_motion_joints_known_s += dt;
            ev.self_motion_robot_still_s += *robot_still ? dt : 0;
          }
        }
        if (!moves) ev.still_alone_s += dt;
        // evidence about the robot: only from frames where the entity is alone
        for (int h = 0; h < 2; ++h)
          Accumulate(hands[h], ve, moves, decay, dt, v2, &ev.sum_eh[h], &ev.sum_ee[h], &ev.sum_hh[h], ev.joint[h]);
      }
    }
    Decide(&ev);
    e.category = ev.category;
    e.category_confidence = ev.confidence;
  }
  // forget the evidence of entities the tracker has forgotten
  for (auto it = evidence_.begin(); it != evidence_.end();)
    it = present.count(it->first) ? std::next(it) : evidence_.erase(it);
}

}  // namespace macsi::perception
