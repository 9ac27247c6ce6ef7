#include "macsi/perception/categories/categorizer.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "macsi/perception/categories/hand_projection.h"

namespace macsi::perception {

double EntityEvidence::Correlation(Arm hand) const {
  const int h = static_cast<int>(hand);
  const double denom = std::sqrt(sum_ee[h] * sum_hh[h]);
  return denom > 1e-9 ? sum_eh[h] / denom : 0;
}

std::optional<double> EntityEvidence::MutualInformation(Arm hand) const {
  const int h = static_cast<int>(hand);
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

Categorizer::Categorizer(const CategorizerConfig& config) : config_(config) {}

const EntityEvidence* Categorizer::Evidence(int id) const {
  auto it = evidence_.find(id);
  return it == evidence_.end() ? nullptr : &it->second;
}

void Categorizer::Decide(EntityEvidence* ev) const {
  // the hand whose motion this entity follows best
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
  if (ev->self_motion_s >= config_.min_self_motion_s) {
    if (follows) {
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
      if (connected) {
        if (moves) ev.moved_connected_s += dt;
      } else {
        const bool grace = now - ev.last_connected_s < config_.post_contact_grace_s;
        if (moves && !grace) ev.self_motion_s += dt;
        if (!moves) ev.still_alone_s += dt;
        // evidence about the robot: only from frames where the entity is alone
        for (int h = 0; h < 2; ++h) {
          ev.sum_eh[h] *= decay;
          ev.sum_ee[h] *= decay;
          ev.sum_hh[h] *= decay;
          for (auto& row : ev.joint[h])
            for (double& x : row) x *= decay;
          if (!hands[h]) continue;
          const Vec2 vh = hands[h]->velocity_px_s;
          const bool hand_moves = vh.squaredNorm() > v2;
          ev.sum_eh[h] += ve.dot(vh) * dt;
          ev.sum_ee[h] += (ve.squaredNorm() + 0.1 * v2) * dt;  // a floor: noise is not correlation
          ev.sum_hh[h] += (vh.squaredNorm() + 0.1 * v2) * dt;
          ev.joint[h][moves][hand_moves] += dt;
        }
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
