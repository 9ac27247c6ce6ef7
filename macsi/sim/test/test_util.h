#pragma once
// Helpers shared by the sim tests.

#include <memory>

#include "macsi/sim/catalogue.h"
#include "macsi/sim/world.h"

namespace macsi::sim::testing {

inline const ObjectCatalogue& Toys() {
  static const ObjectCatalogue* cat = new ObjectCatalogue(ObjectCatalogue::LoadToys(DefaultAssetDir()));
  return *cat;
}

inline ObjectPlacement At(const std::string& id, double x, double y, double yaw_deg = 0,
                          const std::string& side = "") {
  ObjectPlacement p;
  p.id = id;
  p.position = Vec2(x, y);
  p.yaw_rad = yaw_deg * M_PI / 180.0;
  p.side = side;
  return p;
}

inline SceneSpec Scene(std::vector<ObjectPlacement> objects, uint64_t seed = 1, bool noise = false) {
  SceneSpec s;
  s.seed = seed;
  s.objects = std::move(objects);
  s.camera.noise = noise;
  return s;
}

}  // namespace macsi::sim::testing
