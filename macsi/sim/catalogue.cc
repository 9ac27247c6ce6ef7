#include "macsi/sim/catalogue.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include <tinyxml2.h>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/common/yaml_reader.h"

#ifndef MACSI_DEFAULT_ASSET_DIR
#error "MACSI_DEFAULT_ASSET_DIR must be defined by the build"
#endif
#ifndef MACSI_DEFAULT_SHARED_DATA
#error "MACSI_DEFAULT_SHARED_DATA must be defined by the build"
#endif

namespace macsi::sim {

namespace fs = std::filesystem;

int ObjectSpec::SideIndex(const std::string& side_name) const {
  std::ostringstream known;
  for (size_t i = 0; i < sides.size(); ++i) {
    if (sides[i].name == side_name) return static_cast<int>(i);
    known << (i ? ", " : "") << sides[i].name;
  }
  Fail("object '", id, "' has no resting side '", side_name, "' (sides: ", known.str(), ")");
}

const ObjectSpec& ObjectCatalogue::Get(const std::string& id) const {
  auto it = objects_.find(id);
  if (it != objects_.end()) return it->second;
  std::ostringstream known;
  for (size_t i = 0; i < order_.size(); ++i) known << (i ? ", " : "") << order_[i];
  Fail("unknown object '", id, "' (known objects: ", known.str(), ")");
}

void ObjectCatalogue::Add(ObjectSpec spec) {
  if (objects_.count(spec.id)) Fail("catalogue: object id '", spec.id, "' defined twice");
  order_.push_back(spec.id);
  objects_.emplace(spec.id, std::move(spec));
}

void ObjectCatalogue::Merge(const ObjectCatalogue& other) {
  for (const auto& id : other.order_) Add(other.objects_.at(id));
}

namespace {

// Makes every file="..." attribute under node absolute, relative to base.
void AbsolutiseFiles(tinyxml2::XMLElement* e, const fs::path& base) {
  for (; e; e = e->NextSiblingElement()) {
    if (const char* f = e->Attribute("file")) {
      fs::path p(f);
      if (p.is_relative()) e->SetAttribute("file", (base / p).lexically_normal().c_str());
    }
    AbsolutiseFiles(e->FirstChildElement(), base);
  }
}

std::string PrintXml(tinyxml2::XMLDocument& doc) {
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

Quat AxisAngleDeg(const std::vector<double>& v, const std::string& context) {
  if (v.size() != 4) Fail(context, ": axis_angle must be [x, y, z, degrees]");
  Vec3 axis(v[0], v[1], v[2]);
  if (axis.norm() < 1e-9) Fail(context, ": axis_angle axis must not be zero");
  return Quat(Eigen::AngleAxisd(v[3] * M_PI / 180.0, axis.normalized()));
}

}  // namespace

ObjectCatalogue ObjectCatalogue::LoadToys(const fs::path& asset_dir) {
  const fs::path file = asset_dir / "catalogue.yaml";
  YamlReader root(LoadYamlFile(file), file.string());
  ObjectCatalogue cat;
  cat.name_ = "toys";
  for (YamlReader& r : root.Sequence("objects")) {
    ObjectSpec spec;
    std::string mjcf_file;
    r.Require("id", &spec.id);
    r.Require("name", &spec.name);
    r.Require("file", &mjcf_file);
    r.Read("footprint_m", &spec.footprint_m);
    for (YamlReader& s : r.Sequence("sides")) {
      RestingSide side;
      std::vector<double> aa;
      s.Require("name", &side.name);
      s.Require("axis_angle", &aa);
      s.Read("random", &side.random_orientation);
      side.rotation = AxisAngleDeg(aa, s.context());
      s.Finish();
      spec.sides.push_back(side);
    }
    r.Finish();
    if (spec.sides.empty()) Fail(r.context(), ": object '", spec.id, "' has no resting sides");
    const fs::path mjcf_path = asset_dir / mjcf_file;
    tinyxml2::XMLDocument doc;
    if (doc.LoadFile(mjcf_path.c_str()) != tinyxml2::XML_SUCCESS)
      Fail(mjcf_path.string(), ": cannot parse MJCF: ", doc.ErrorStr());
    AbsolutiseFiles(doc.RootElement(), mjcf_path.parent_path());
    spec.mjcf = PrintXml(doc);
    cat.Add(std::move(spec));
  }
  root.Finish();
  return cat;
}

ObjectCatalogue ObjectCatalogue::LoadYcb(const fs::path& ycb_dir) {
  // Each YCB object is two MJCF includes: assets_<key>.xml (mesh, texture, material) and
  // body_<key>.xml (a visual mesh geom and a collision geom, euler angles in radians).
  struct Entry {
    const char* key;
    const char* id;
    const char* name;
    double footprint;
    bool can_lie;
  };
  const Entry kEntries[] = {
      {"002_master_chef_can", "master_chef_can", "master chef can", 0.07, true},
      {"003_cracker_box", "cracker_box", "cracker box", 0.12, true},
      {"004_sugar_box", "sugar_box", "sugar box", 0.1, true},
      {"005_tomato_soup_can", "tomato_soup_can", "tomato soup can", 0.06, true},
      {"006_mustard_bottle", "mustard_bottle", "mustard bottle", 0.1, false},
      {"007_tuna_fish_can", "tuna_fish_can", "tuna fish can", 0.06, false},
      {"008_pudding_box", "pudding_box", "pudding box", 0.08, true},
      {"009_gelatin_box", "gelatin_box", "gelatin box", 0.07, true},
      {"010_potted_meat_can", "potted_meat_can", "potted meat can", 0.07, true},
      {"035_power_drill", "power_drill", "power drill", 0.13, false},
  };
  ObjectCatalogue cat;
  cat.name_ = "ycb";
  const fs::path inc = ycb_dir / "includes";
  for (const Entry& e : kEntries) {
    tinyxml2::XMLDocument assets, body;
    const fs::path af = inc / (std::string("assets_") + e.key + ".xml");
    const fs::path bf = inc / (std::string("body_") + e.key + ".xml");
    if (assets.LoadFile(af.c_str()) != tinyxml2::XML_SUCCESS) Fail(af.string(), ": cannot parse: ", assets.ErrorStr());
    if (body.LoadFile(bf.c_str()) != tinyxml2::XML_SUCCESS) Fail(bf.string(), ": cannot parse: ", body.ErrorStr());

    tinyxml2::XMLDocument out;
    auto* root = out.NewElement("mujoco");
    root->SetAttribute("model", e.id);
    out.InsertEndChild(root);
    auto* out_asset = root->InsertNewChildElement("asset");
    const auto* in_asset = assets.RootElement()->FirstChildElement("asset");
    if (!in_asset) Fail(af.string(), ": no <asset>");
    for (const auto* a = in_asset->FirstChildElement(); a; a = a->NextSiblingElement()) {
      auto* c = a->DeepClone(&out)->ToElement();
      if (const char* f = c->Attribute("file")) {
        // the includes refer to ../YCB_sim/<sub>/<file>; the data lives in <ycb_dir>/<sub>/
        fs::path p(f);
        c->SetAttribute("file", (ycb_dir / p.parent_path().filename() / p.filename()).c_str());
      }
      out_asset->InsertEndChild(c);
    }
    auto* b = root->InsertNewChildElement("body");
    b->SetAttribute("name", e.id);
    b->SetAttribute("childclass", "object");
    int n = 0;
    for (const auto* g = body.RootElement()->FirstChildElement("geom"); g; g = g->NextSiblingElement("geom")) {
      auto* c = g->DeepClone(&out)->ToElement();
      const std::string cls = c->Attribute("class") ? c->Attribute("class") : "";
      c->DeleteAttribute("class");
      c->SetAttribute("name", (std::string(e.id) + "_geom" + std::to_string(n++)).c_str());
      if (cls == "ycb_viz") {
        c->SetAttribute("class", "visual");
        c->SetAttribute("type", "mesh");
        c->SetAttribute("mass", "0");
      } else {
        c->SetAttribute("rgba", "0 0 0 0");
        c->SetAttribute("group", "3");
      }
      if (const char* eul = c->Attribute("euler")) {
        std::istringstream is(eul);
        double r = 0, p = 0, y = 0;
        is >> r >> p >> y;
        // MuJoCo's default euler sequence "xyz" (intrinsic) in radians
        Quat q = Quat(Eigen::AngleAxisd(r, Vec3::UnitX())) * Quat(Eigen::AngleAxisd(p, Vec3::UnitY())) *
                 Quat(Eigen::AngleAxisd(y, Vec3::UnitZ()));
        c->DeleteAttribute("euler");
        std::ostringstream qs;
        qs.precision(12);
        qs << q.w() << " " << q.x() << " " << q.y() << " " << q.z();
        c->SetAttribute("quat", qs.str().c_str());
      }
      b->InsertEndChild(c);
    }
    ObjectSpec spec;
    spec.id = e.id;
    spec.name = e.name;
    spec.footprint_m = e.footprint;
    spec.mjcf = PrintXml(out);
    spec.sides.push_back({"upright", Quat::Identity(), false});
    if (e.can_lie) spec.sides.push_back({"lying", Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX())), false});
    cat.Add(std::move(spec));
  }
  return cat;
}

fs::path DefaultAssetDir() {
  if (const char* env = std::getenv("MACSI_ASSETS"); env && *env) return env;
  return MACSI_DEFAULT_ASSET_DIR;
}

fs::path DefaultSharedDataDir() {
  if (const char* env = std::getenv("MACSI_SHARED_DATA"); env && *env) return env;
  return MACSI_DEFAULT_SHARED_DATA;
}

ObjectCatalogue LoadDefaultCatalogue() {
  ObjectCatalogue cat = ObjectCatalogue::LoadToys(DefaultAssetDir());
  const fs::path ycb = DefaultSharedDataDir() / "ycb";
  if (fs::exists(ycb / "includes")) cat.Merge(ObjectCatalogue::LoadYcb(ycb));
  return cat;
}

}  // namespace macsi::sim
