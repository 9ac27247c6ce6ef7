#include "macsi/sim/scene.h"

#include <cmath>
#include <sstream>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/common/random.h"
#include "macsi/common/yaml_reader.h"

namespace macsi::sim {

SceneSpec ParseSceneYaml(const std::string& text, const std::string& context) {
  YamlReader r(LoadYamlString(text, context), context);
  SceneSpec s;
  r.Read("seed", &s.seed);
  for (YamlReader& o : r.Sequence("objects")) {
    ObjectPlacement p;
    o.Require("id", &p.id);
    std::vector<double> pos;
    if (o.Read("position", &pos)) {
      if (pos.size() != 2) Fail(o.context(), ": position must be [x, y] in metres");
      p.position = Vec2(pos[0], pos[1]);
    }
    double yaw_deg = 0;
    o.Read("yaw_deg", &yaw_deg);
    p.yaw_rad = yaw_deg * M_PI / 180.0;
    o.Read("side", &p.side);
    o.Finish();
    s.objects.push_back(p);
  }
  YamlReader cam = r.Child("camera");
  cam.Read("width", &s.camera.width);
  cam.Read("height", &s.camera.height);
  cam.Read("fps", &s.camera.fps);
  cam.Read("noise", &s.camera.noise);
  cam.Finish();
  r.Finish();
  if (s.camera.width < 16 || s.camera.height < 16 || s.camera.width > 4096 || s.camera.height > 4096)
    Fail(context, ": camera width and height must be within 16..4096");
  if (!(s.camera.fps > 0)) Fail(context, ": camera fps must be > 0");
  return s;
}

SceneSpec ReadSceneYaml(const std::filesystem::path& path) {
  return ParseSceneYaml(ReadFile(path), path.string());
}

std::string SceneToYaml(const SceneSpec& s) {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "seed" << YAML::Value << s.seed;
  e << YAML::Key << "objects" << YAML::Value << YAML::BeginSeq;
  for (const auto& o : s.objects) {
    e << YAML::BeginMap << YAML::Key << "id" << YAML::Value << o.id;
    if (o.position) {
      e << YAML::Key << "position" << YAML::Value << YAML::Flow << YAML::BeginSeq << o.position->x()
        << o.position->y() << YAML::EndSeq;
    }
    e << YAML::Key << "yaw_deg" << YAML::Value << o.yaw_rad * 180.0 / M_PI;
    if (!o.side.empty()) e << YAML::Key << "side" << YAML::Value << o.side;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "camera" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "width" << YAML::Value << s.camera.width;
  e << YAML::Key << "height" << YAML::Value << s.camera.height;
  e << YAML::Key << "fps" << YAML::Value << s.camera.fps;
  e << YAML::Key << "noise" << YAML::Value << s.camera.noise;
  e << YAML::EndMap << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

void SceneSpec::Validate(const ObjectCatalogue& catalogue, const TableGeometry& table) const {
  for (size_t i = 0; i < objects.size(); ++i) {
    const ObjectPlacement& p = objects[i];
    const ObjectSpec& spec = catalogue.Get(p.id);
    if (!p.side.empty()) spec.SideIndex(p.side);
    for (size_t j = 0; j < i; ++j)
      if (objects[j].id == p.id) Fail("scene: object '", p.id, "' listed twice");
    if (!p.position) continue;
    const Vec2 xy = *p.position;
    const double r = spec.footprint_m;
    if (xy.x() - r < table.x_min || xy.x() + r > table.x_max || xy.y() - r < table.y_min ||
        xy.y() + r > table.y_max) {
      Fail("scene: object '", p.id, "' at (", xy.x(), ", ", xy.y(), ") is off the table (x in [",
           table.x_min, ", ", table.x_max, "], y in [", table.y_min, ", ", table.y_max,
           "], keeping its ", r, " m footprint on it)");
    }
    for (size_t j = 0; j < i; ++j) {
      const ObjectPlacement& q = objects[j];
      if (!q.position) continue;
      const double d = (*q.position - xy).norm();
      const double need = r + catalogue.Get(q.id).footprint_m;
      if (d < need * 0.8) {
        Fail("scene: object '", p.id, "' at (", xy.x(), ", ", xy.y(), ") is inside object '", q.id,
             "' at (", q.position->x(), ", ", q.position->y(), "): centres ", d, " m apart, need ",
             need * 0.8, " m");
      }
    }
  }
}

SceneSpec MakeTableScene(const std::vector<std::string>& ids, const ObjectCatalogue& catalogue,
                         uint64_t seed, bool random_sides) {
  SceneSpec s;
  s.seed = seed;
  Rng rng = Rng::Stream(seed, "table_scene");
  const int n = static_cast<int>(ids.size());
  // a grid in the workspace, as square as the count allows, rows along y
  const int cols = std::max(1, static_cast<int>(std::ceil(std::sqrt(n * 1.6))));
  const double dx = 0.2, dy = 0.22;
  for (int i = 0; i < n; ++i) {
    const ObjectSpec& spec = catalogue.Get(ids[i]);
    ObjectPlacement p;
    p.id = ids[i];
    const int r = i / cols, c = i % cols;
    const int in_row = std::min(cols, n - r * cols);
    p.position = Vec2(0.30 + r * dx, ((in_row - 1) / 2.0 - c) * dy);
    p.yaw_rad = rng.Uniform(-M_PI, M_PI);
    const int side = random_sides ? rng.UniformInt(static_cast<int>(spec.sides.size())) : 0;
    p.side = spec.sides[side].name;
    s.objects.push_back(p);
  }
  return s;
}

}  // namespace macsi::sim
