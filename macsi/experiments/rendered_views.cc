#include "macsi/experiments/rendered_views.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "macsi/common/error.h"
#include "macsi/common/random.h"
#include "macsi/experiments/push_statistics.h"
#include "macsi/perception/appearance/appearance_model.h"
#include "macsi/sim/world.h"

namespace macsi::experiments {

namespace {

// What the robot sees of the object alone at placement p: the whole frame cut by the object's
// mask (its appearance input) and the object's box; nullopt when perception finds no object.
struct Seen {
  appearance::AppearanceInput input;
  cv::Rect box;
};
std::optional<Seen> Look(const sim::ObjectCatalogue& catalogue, const sim::ObjectPlacement& p, uint64_t noise_seed,
                         const std::vector<Vec3>& home_hands, const StillSceneConfig& still) {
  sim::SceneSpec scene;
  scene.seed = noise_seed;
  scene.objects.push_back(p);
  auto world = sim::World::Create(scene, catalogue);
  const RgbdFrame frame = world->Render(sim::kOverheadCamera);
  const StillScene seen = ObserveStillScene(frame, nullptr, home_hands, still);
  const ObjectCandidate* obj = seen.largest();
  if (!obj) return std::nullopt;
  return Seen{AppearanceInputOf(frame, *obj), obj->box};
}

}  // namespace

RenderedViews RenderObjectViews(const sim::ObjectCatalogue& catalogue, const std::vector<std::string>& ids,
                                const RenderedViewsConfig& config, const std::vector<Vec3>& home_hands) {
  if (config.train < 1 || config.test < 1) Fail("rendered views: train and test must be at least 1");
  RenderedViews out;
  for (const std::string& id : ids) {
    const sim::ObjectSpec& spec = catalogue.Get(id);
    Rng rng = Rng::Stream(config.seed, "rendered_views/" + id);
    // a large object keeps its footprint on the table
    const sim::TableGeometry table;
    const double x_lo = std::max(config.x_min, table.x_min + spec.footprint_m + 0.005);
    const double x_hi = std::max(x_lo, config.x_max);
    for (int v = 0; v < config.train + config.test; ++v) {
      std::shared_ptr<appearance::AppearanceInput> input;
      for (int attempt = 0; attempt < 5 && !input; ++attempt) {
        const uint64_t noise_seed = rng.NextU64();
        sim::ObjectPlacement p;
        p.id = id;
        p.position = Vec2(rng.Uniform(x_lo, x_hi), rng.Uniform(config.y_min, config.y_max));
        p.yaw_rad = rng.Uniform(-M_PI, M_PI);
        p.side = spec.sides[rng.UniformInt(static_cast<int>(spec.sides.size()))].name;
        if (const std::optional<Seen> seen = Look(catalogue, p, noise_seed, home_hands, config.still)) {
          // kept as a crop around the object (with a margin) to hold many views in memory
          const appearance::AppearanceInput& whole = seen->input;
          const cv::Rect& box = seen->box;
          const int m = 12;
          const cv::Rect roi = cv::Rect(box.x - m, box.y - m, box.width + 2 * m, box.height + 2 * m) &
                               cv::Rect(0, 0, whole.bgr.cols, whole.bgr.rows);
          auto crop = std::make_shared<appearance::AppearanceInput>();
          crop->bgr = whole.bgr(roi).clone();
          if (!whole.mask.empty()) crop->mask = whole.mask(roi).clone();
          if (!whole.depth.empty()) crop->depth = whole.depth(roi).clone();
          input = crop;
        } else {
          ++out.redrawn;
        }
      }
      if (!input) Fail("rendered views: perception found no object in 5 renders of ", id);
      appearance::BenchSample s;
      s.name = id + "_" + std::to_string(v);
      s.label = id;
      s.train = v < config.train;
      s.load = [input] { return *input; };
      out.samples.push_back(std::move(s));
    }
  }
  return out;
}

namespace {

// A number as a short key ("5", "0.07").
std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

nlohmann::json MeasureViewStability(const sim::ObjectCatalogue& catalogue, const std::vector<std::string>& ids,
                                    const ViewStabilityConfig& config, const std::vector<Vec3>& home_hands,
                                    const appearance::AppearanceConfig& appearance,
                                    const std::function<void(int done)>& on_base) {
  if (config.bases < 1) Fail("view stability: bases must be at least 1");
  if (!(config.x_min < config.x_max && config.y_min < config.y_max)) Fail("view stability: empty placement region");
  for (const std::string& id : ids) catalogue.Get(id);  // unknown ids fail before any rendering

  std::vector<std::string> changes = {"again"};
  for (double d : config.moves_m) changes.push_back("moved_" + Number(d * 1000) + "mm");
  for (double a : config.turns_deg) changes.push_back("turned_" + Number(a) + "deg");
  changes.push_back("other_side");

  std::map<std::string, std::vector<double>> all;                              // by change
  std::map<std::string, std::map<std::string, std::vector<double>>> by_object;  // by object, change
  // by object, resting side of the base pose, change; and the bases learned on each side
  std::map<std::string, std::map<std::string, std::map<std::string, std::vector<double>>>> by_side;
  std::map<std::string, std::map<std::string, int>> side_bases;
  int not_seen = 0, done = 0;
  auto base_done = [&] {
    if (on_base) on_base(++done);
  };
  for (const std::string& id : ids) {
    const sim::ObjectSpec& spec = catalogue.Get(id);
    Rng rng = Rng::Stream(config.seed, "view_stability/" + id);
    for (int b = 0; b < config.bases; ++b) {
      sim::ObjectPlacement base;
      base.id = id;
      base.position = Vec2(rng.Uniform(config.x_min, config.x_max), rng.Uniform(config.y_min, config.y_max));
      base.yaw_rad = rng.Uniform(-M_PI, M_PI);
      const int side = rng.UniformInt(static_cast<int>(spec.sides.size()));
      base.side = spec.sides[side].name;
      const std::optional<Seen> first = Look(catalogue, base, rng.NextU64(), home_hands, config.still);
      appearance::AppearanceModel model(appearance);
      if (!first || !model.Learn(first->input, id).learned) {
        ++not_seen;
        base_done();
        continue;
      }
      ++side_bases[id][base.side];
      auto score = [&](const std::string& change, const sim::ObjectPlacement& p) {
        const std::optional<Seen> seen = Look(catalogue, p, rng.NextU64(), home_hands, config.still);
        if (!seen) {
          ++not_seen;
          return;
        }
        const double l = model.Recognize(seen->input).BestLikelihood();
        all[change].push_back(l);
        by_object[id][change].push_back(l);
        by_side[id][base.side][change].push_back(l);
      };
      score("again", base);
      for (size_t i = 0; i < config.moves_m.size(); ++i) {
        // a direction that keeps the object in the region (the last one tried otherwise)
        sim::ObjectPlacement p = base;
        for (int attempt = 0; attempt < 16; ++attempt) {
          const double dir = rng.Uniform(-M_PI, M_PI);
          p.position = *base.position + config.moves_m[i] * Vec2(std::cos(dir), std::sin(dir));
          if (p.position->x() >= config.x_min && p.position->x() <= config.x_max &&
              p.position->y() >= config.y_min && p.position->y() <= config.y_max)
            break;
        }
        score(changes[1 + i], p);
      }
      for (size_t i = 0; i < config.turns_deg.size(); ++i) {
        sim::ObjectPlacement p = base;
        p.yaw_rad += (rng.Uniform() < 0.5 ? -1 : 1) * config.turns_deg[i] * M_PI / 180;
        score(changes[1 + config.moves_m.size() + i], p);
      }
      for (int s = 0; s < static_cast<int>(spec.sides.size()); ++s) {
        if (s == side) continue;
        sim::ObjectPlacement p = base;
        p.side = spec.sides[s].name;
        score("other_side", p);
      }
      base_done();
    }
  }

  nlohmann::json out;
  out["objects"] = ids;
  out["bases_per_object"] = config.bases;
  out["seed"] = config.seed;
  out["changes"] = nlohmann::json::array();
  for (const std::string& c : changes) {
    const std::vector<double>& v = all[c];
    const Quartiles q = QuartilesOf(v);
    nlohmann::json shares;
    for (double t : {0.07, 0.10, 0.25}) {
      const auto n = std::count_if(v.begin(), v.end(), [t](double l) { return l >= t; });
      shares[Number(t)] = v.empty() ? 0.0 : static_cast<double>(n) / v.size();
    }
    out["changes"].push_back({{"change", c}, {"n", q.n}, {"q1", q.q1}, {"median", q.median}, {"q3", q.q3},
                              {"share_at_or_above", shares}});
  }
  for (const auto& [id, per] : by_object)
    for (const auto& [c, v] : per) out["per_object"][id][c] = QuartilesOf(v).median;
  for (const auto& [id, sides] : side_bases)
    for (const auto& [side, n] : sides) {
      nlohmann::json& js = out["per_side"][id][side];
      js["bases"] = n;
      for (const auto& [c, v] : by_side[id][side]) js[c] = QuartilesOf(v).median;
    }
  out["not_seen"] = not_seen;
  return out;
}

}  // namespace macsi::experiments
