#include "macsi/perception/appearance/appearance_config.h"

#include <sstream>

#include <yaml-cpp/yaml.h>

#include "macsi/common/error.h"

namespace macsi::appearance {

namespace {

// One list of fields per section, shared by reading and writing.
template <typename V>
void VisitCrop(CropConfig& c, V& v) {
  v("size_px", c.size_px);
  v("margin_px", c.margin_px);
  v("mask_dilation_px", c.mask_dilation_px);
  v("max_depth_deviation_m", c.max_depth_deviation_m);
  v("scale_steps_per_octave", c.scale_steps_per_octave);
  v("pixel_lattice", c.pixel_lattice);
  v("learn_phase_shifts", c.learn_phase_shifts);
  v("learn_turns_deg", c.learn_turns_deg);
  v("learn_turn_steps", c.learn_turn_steps);
}
template <typename V>
void VisitKeypoints(KeypointConfig& c, V& v) {
  v("type", c.type);
  v("max_keypoints", c.max_keypoints);
  v("sift_contrast_threshold", c.sift_contrast_threshold);
  v("sift_edge_threshold", c.sift_edge_threshold);
  v("pre_blur_px", c.pre_blur_px);
  v("orb_fast_threshold", c.orb_fast_threshold);
  v("orb_upscale", c.orb_upscale);
  v("orb_patch_size", c.orb_patch_size);
}
template <typename V>
void VisitSuperpixels(SuperpixelConfig& c, V& v) {
  v("enabled", c.enabled);
  v("num_superpixels", c.num_superpixels);
  v("num_levels", c.num_levels);
  v("iterations", c.iterations);
  v("min_mask_fraction", c.min_mask_fraction);
  v("min_area_px", c.min_area_px);
}
template <typename V>
void VisitDictionary(DictionaryConfig& c, V& v) {
  v("sift_word_radius", c.sift_word_radius);
  v("orb_word_radius", c.orb_word_radius);
  v("colour_word_radius", c.colour_word_radius);
  v("linear_block", c.linear_block);
  v("trees", c.trees);
  v("max_checks", c.max_checks);
  v("leaf_size", c.leaf_size);
}
template <typename V>
void VisitMid(MidFeatureConfig& c, V& v) {
  v("keypoint_neighbours", c.keypoint_neighbours);
  v("triple_neighbours", c.triple_neighbours);
  v("max_pair_distance_scale", c.max_pair_distance_scale);
  v("angle_bins", c.angle_bins);
  v("orientation_bins", c.orientation_bins);
  v("distance_bins", c.distance_bins);
  v("colour_pairs", c.colour_pairs);
  v("colour_triples", c.colour_triples);
  v("colour_direction_bins", c.colour_direction_bins);
  v("keypoint_colour_pairs", c.keypoint_colour_pairs);
}
template <typename V>
void VisitRecognition(RecognitionConfig& c, V& v) {
  v("query_words", c.query_words);
  v("query_word_slack", c.query_word_slack);
  v("query_radius_factor", c.query_radius_factor);
  v("split_soft_votes", c.split_soft_votes);
  v("sqrt_counts", c.sqrt_counts);
  v("keypoint_weight", c.keypoint_weight);
  v("keypoint_colour_weight", c.keypoint_colour_weight);
  v("colour_weight", c.colour_weight);
  v("new_view_likelihood", c.new_view_likelihood);
  v("unknown_likelihood", c.unknown_likelihood);
  v("same_entity_likelihood", c.same_entity_likelihood);
  v("max_results", c.max_results);
  v("min_part_features", c.min_part_features);
  v("min_part_seeds", c.min_part_seeds);
  v("connected_crop_scale", c.connected_crop_scale);
  v("max_parts", c.max_parts);
}

template <typename V>
void VisitAll(AppearanceConfig& c, V& v) {
  v.Section("crop", [&](V& s) { VisitCrop(c.crop, s); });
  v.Section("keypoints", [&](V& s) { VisitKeypoints(c.keypoints, s); });
  v.Section("superpixels", [&](V& s) { VisitSuperpixels(c.superpixels, s); });
  v.Section("dictionary", [&](V& s) { VisitDictionary(c.dictionary, s); });
  v.Section("mid", [&](V& s) { VisitMid(c.mid, s); });
  v.Section("recognition", [&](V& s) { VisitRecognition(c.recognition, s); });
  v("seed", c.seed);
}

class Reader {
 public:
  explicit Reader(YamlReader& r) : r_(r) {}
  template <typename F>
  void Section(const std::string& key, F&& f) {
    YamlReader child = r_.Child(key);
    Reader sub(child);
    f(sub);
    child.Finish();
  }
  template <typename T>
  void operator()(const std::string& key, T& value) {
    r_.Read(key, &value);
  }
  void operator()(const std::string& key, KeypointType& value) {
    std::string name;
    if (r_.Read(key, &name)) value = ParseKeypointType(name);
  }

 private:
  YamlReader& r_;
};

class Writer {
 public:
  explicit Writer(YAML::Emitter& e) : e_(e) {}
  template <typename F>
  void Section(const std::string& key, F&& f) {
    e_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    f(*this);
    e_ << YAML::EndMap;
  }
  template <typename T>
  void operator()(const std::string& key, T& value) {
    e_ << YAML::Key << key << YAML::Value << value;
  }
  void operator()(const std::string& key, KeypointType& value) {
    e_ << YAML::Key << key << YAML::Value << KeypointTypeName(value);
  }

 private:
  YAML::Emitter& e_;
};

void Positive(const char* name, double v) {
  if (!(v > 0)) Fail("appearance config: ", name, " must be > 0, got ", v);
}
void AtLeast(const char* name, double v, double lo) {
  if (!(v >= lo)) Fail("appearance config: ", name, " must be >= ", lo, ", got ", v);
}

}  // namespace

KeypointType ParseKeypointType(const std::string& name) {
  if (name == "sift") return KeypointType::kSift;
  if (name == "orb") return KeypointType::kOrb;
  Fail("unknown keypoint type '", name, "' (expected sift or orb)");
}

std::string KeypointTypeName(KeypointType type) {
  return type == KeypointType::kOrb ? "orb" : "sift";
}

void AppearanceConfig::Validate() const {
  AtLeast("crop.size_px", crop.size_px, 32);
  AtLeast("crop.margin_px", crop.margin_px, 0);
  AtLeast("crop.mask_dilation_px", crop.mask_dilation_px, 0);
  AtLeast("crop.max_depth_deviation_m", crop.max_depth_deviation_m, 0);
  AtLeast("keypoints.max_keypoints", keypoints.max_keypoints, 1);
  Positive("keypoints.sift_contrast_threshold", keypoints.sift_contrast_threshold);
  Positive("keypoints.sift_edge_threshold", keypoints.sift_edge_threshold);
  AtLeast("keypoints.pre_blur_px", keypoints.pre_blur_px, 0);
  AtLeast("keypoints.orb_fast_threshold", keypoints.orb_fast_threshold, 1);
  AtLeast("keypoints.orb_upscale", keypoints.orb_upscale, 1);
  AtLeast("keypoints.orb_patch_size", keypoints.orb_patch_size, 7);
  AtLeast("superpixels.num_superpixels", superpixels.num_superpixels, 4);
  AtLeast("superpixels.num_levels", superpixels.num_levels, 1);
  AtLeast("superpixels.iterations", superpixels.iterations, 1);
  if (superpixels.min_mask_fraction < 0 || superpixels.min_mask_fraction > 1)
    Fail("appearance config: superpixels.min_mask_fraction must be in [0, 1], got ",
         superpixels.min_mask_fraction);
  AtLeast("superpixels.min_area_px", superpixels.min_area_px, 0);
  Positive("dictionary.sift_word_radius", dictionary.sift_word_radius);
  Positive("dictionary.orb_word_radius", dictionary.orb_word_radius);
  Positive("dictionary.colour_word_radius", dictionary.colour_word_radius);
  AtLeast("dictionary.linear_block", dictionary.linear_block, 8);
  AtLeast("dictionary.trees", dictionary.trees, 1);
  AtLeast("dictionary.max_checks", dictionary.max_checks, 1);
  AtLeast("dictionary.leaf_size", dictionary.leaf_size, 1);
  AtLeast("mid.keypoint_neighbours", mid.keypoint_neighbours, 1);
  AtLeast("mid.triple_neighbours", mid.triple_neighbours, 0);
  if (mid.triple_neighbours > mid.keypoint_neighbours)
    Fail("appearance config: mid.triple_neighbours (", mid.triple_neighbours,
         ") must not exceed mid.keypoint_neighbours (", mid.keypoint_neighbours, ")");
  Positive("mid.max_pair_distance_scale", mid.max_pair_distance_scale);
  AtLeast("mid.angle_bins", mid.angle_bins, 1);
  AtLeast("mid.orientation_bins", mid.orientation_bins, 1);
  AtLeast("crop.scale_steps_per_octave", crop.scale_steps_per_octave, 0);
  if (crop.learn_phase_shifts < 0 || crop.learn_phase_shifts > 3)
    Fail("appearance config: crop.learn_phase_shifts must be 0, 1, 2 or 3, got ", crop.learn_phase_shifts);
  if (crop.learn_turns_deg < 0 || crop.learn_turns_deg > 180)
    Fail("appearance config: crop.learn_turns_deg must be in [0, 180] degrees, got ", crop.learn_turns_deg);
  AtLeast("crop.learn_turn_steps", crop.learn_turn_steps, 1);
  AtLeast("mid.distance_bins", mid.distance_bins, 1);
  AtLeast("mid.colour_direction_bins", mid.colour_direction_bins, 1);
  AtLeast("recognition.query_words", recognition.query_words, 1);
  AtLeast("recognition.query_word_slack", recognition.query_word_slack, 1);
  Positive("recognition.query_radius_factor", recognition.query_radius_factor);
  if (recognition.new_view_likelihood < 0 || recognition.new_view_likelihood > 1)
    Fail("appearance config: recognition.new_view_likelihood must be in [0, 1], got ",
         recognition.new_view_likelihood);
  if (recognition.unknown_likelihood < 0 || recognition.unknown_likelihood > 1)
    Fail("appearance config: recognition.unknown_likelihood must be in [0, 1], got ",
         recognition.unknown_likelihood);
  Positive("recognition.keypoint_weight", recognition.keypoint_weight);
  Positive("recognition.keypoint_colour_weight", recognition.keypoint_colour_weight);
  Positive("recognition.colour_weight", recognition.colour_weight);
  if (recognition.same_entity_likelihood < 0 || recognition.same_entity_likelihood > 1)
    Fail("appearance config: recognition.same_entity_likelihood must be in [0, 1], got ",
         recognition.same_entity_likelihood);
  AtLeast("recognition.max_results", recognition.max_results, 1);
  AtLeast("recognition.min_part_features", recognition.min_part_features, 1);
  AtLeast("recognition.min_part_seeds", recognition.min_part_seeds, 1);
  AtLeast("recognition.connected_crop_scale", recognition.connected_crop_scale, 1);
  AtLeast("recognition.max_parts", recognition.max_parts, 1);
}

AppearanceConfig ReadAppearanceConfig(YamlReader& reader, const AppearanceConfig& base) {
  AppearanceConfig c = base;
  Reader v(reader);
  VisitAll(c, v);
  reader.Finish();
  c.Validate();
  return c;
}

AppearanceConfig LoadAppearanceConfig(const std::filesystem::path& path) {
  YamlReader r(LoadYamlFile(path), path.string());
  return ReadAppearanceConfig(r);
}

std::string AppearanceConfigToYaml(const AppearanceConfig& config) {
  AppearanceConfig c = config;
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  Writer v(e);
  VisitAll(c, v);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace macsi::appearance
