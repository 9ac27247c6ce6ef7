#include "macsi/experiments/rendered_views.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "macsi/common/error.h"
#include "macsi/common/random.h"
#include "macsi/sim/world.h"

namespace macsi::experiments {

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
        sim::SceneSpec scene;
        scene.seed = rng.NextU64();
        sim::ObjectPlacement p;
        p.id = id;
        p.position = Vec2(rng.Uniform(x_lo, x_hi), rng.Uniform(config.y_min, config.y_max));
        p.yaw_rad = rng.Uniform(-M_PI, M_PI);
        p.side = spec.sides[rng.UniformInt(static_cast<int>(spec.sides.size()))].name;
        scene.objects.push_back(p);
        auto world = sim::World::Create(scene, catalogue);
        const RgbdFrame frame = world->Render(sim::kOverheadCamera);
        const StillScene seen = ObserveStillScene(frame, nullptr, home_hands, config.still);
        if (const ObjectCandidate* obj = seen.largest()) {
          // kept as a crop around the object (with a margin) to hold many views in memory
          const appearance::AppearanceInput whole = AppearanceInputOf(frame, *obj);
          const int m = 12;
          const cv::Rect roi = cv::Rect(obj->box.x - m, obj->box.y - m, obj->box.width + 2 * m, obj->box.height + 2 * m) &
                               cv::Rect(0, 0, frame.bgr.cols, frame.bgr.rows);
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

}  // namespace macsi::experiments
