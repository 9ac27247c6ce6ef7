#pragma once
/// The object catalogues the simulated world can put on the table: the paper's 14 toys (built
/// from MuJoCo primitives, macsi/sim/assets/) and the YCB scanned objects (../shared/data/ycb).

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "macsi/common/geometry.h"

namespace macsi::sim {

/// A stable way for an object to rest on the table.
struct RestingSide {
  std::string name;
  Quat rotation = Quat::Identity();  ///< canonical pose -> this side (before the placement yaw)
  bool random_orientation = false;   ///< any orientation rests (spheres)
};

/// One catalogue entry.
struct ObjectSpec {
  std::string id;    ///< canonical id used everywhere (CLI, configs, results)
  std::string name;  ///< human name ("red bear"), what the caregiver says
  /// MJCF text: <mujoco> with an optional <asset> and one root <body name="id"> in canonical
  /// pose (resting on z = 0). Asset file paths inside are absolute.
  std::string mjcf;
  double footprint_m = 0.1;  ///< radius of the table area the object covers, metres
  std::vector<RestingSide> sides;

  /// Index of the side called name; throws macsi::Error listing the valid sides.
  int SideIndex(const std::string& side_name) const;
};

class ObjectCatalogue {
 public:
  /// The paper's toys from <asset_dir>/catalogue.yaml.
  static ObjectCatalogue LoadToys(const std::filesystem::path& asset_dir);
  /// The YCB objects of <ycb_dir> (includes/, meshes/, textures/); ids like "cracker_box".
  static ObjectCatalogue LoadYcb(const std::filesystem::path& ycb_dir);

  /// Throws macsi::Error naming the unknown id and listing the known ones.
  const ObjectSpec& Get(const std::string& id) const;
  bool Has(const std::string& id) const { return objects_.count(id) > 0; }
  /// Ids in catalogue order.
  const std::vector<std::string>& ids() const { return order_; }
  const std::string& name() const { return name_; }

  /// Adds all entries of other (ids must not clash).
  void Merge(const ObjectCatalogue& other);

 private:
  void Add(ObjectSpec spec);
  std::string name_;
  std::map<std::string, ObjectSpec> objects_;
  std::vector<std::string> order_;
};

/// The asset folder: $MACSI_ASSETS if set, else the source tree's macsi/sim/assets.
std::filesystem::path DefaultAssetDir();
/// The shared data folder: $MACSI_SHARED_DATA if set, else the build's configured default.
std::filesystem::path DefaultSharedDataDir();

/// The 14 toys, plus the YCB objects when the shared data folder holds them.
ObjectCatalogue LoadDefaultCatalogue();

/// The five objects of the paper's experiment III-B.
inline const std::vector<std::string>& ExperimentIIIBObjects() {
  static const std::vector<std::string> kIds = {"gray_dog", "violet_sphere", "red_bear", "yellow_car",
                                                "cubes"};
  return kIds;
}

}  // namespace macsi::sim
