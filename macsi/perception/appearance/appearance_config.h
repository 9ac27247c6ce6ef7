#pragma once
/// Configuration of the appearance module (low-level features, mid-features, incremental
/// dictionaries, views and recognition). One default configuration serves every dataset and
/// experiment; the YAML form is read by ReadAppearanceConfig and written by
/// AppearanceConfigToYaml (unknown keys are an error).

#include <cstdint>
#include <filesystem>
#include <string>

#include "macsi/common/yaml_reader.h"

namespace macsi::appearance {

/// Keypoint detector and descriptor.
enum class KeypointType : uint8_t {
  kSift = 0,  ///< OpenCV SIFT, RootSIFT-normalised 128-D descriptors (the default)
  kOrb = 1,   ///< OpenCV ORB, 256-bit descriptors stored as 0/1 floats (L2² = Hamming)
};

/// "sift" or "orb"; throws macsi::Error naming the accepted values otherwise.
KeypointType ParseKeypointType(const std::string& name);
std::string KeypointTypeName(KeypointType type);

/// Where the object is cut out of the input image before feature extraction.
struct CropConfig {
  int size_px = 128;   ///< the mask's bounding box is rescaled so its longer side has this size, pixels
  int margin_px = 4;   ///< border added around the bounding box before rescaling, pixels of the input
  int mask_dilation_px = 2;  ///< features up to this distance outside the mask still count, crop pixels
  /// With depth, mask pixels farther than this from the mask's median depth are dropped (the
  /// background seen through a loose mask), metres; 0 disables.
  double max_depth_deviation_m = 0.2;
  /// The rescaling factor is rounded to this many steps per octave (0: exact), so that the
  /// mask's bounding box changing by a pixel or two does not resample the crop.
  int scale_steps_per_octave = 0;
  /// When enlarging, the crop is a window of the whole image resampled on one pixel lattice, so
  /// the same image gives the same crop pixels wherever the box starts.
  bool pixel_lattice = false;
  /// Learning also adds to the view it chooses the features of other samplings of the same
  /// crop, so that the view holds the keypoints a slightly moved or turned object shows: the
  /// crop sampled half an input pixel off (1: along x, 2: and along y, 3: and along both; 0:
  /// none), and turned in the image by ±learn_turns_deg, ±2 × learn_turns_deg, ... up to
  /// learn_turn_steps multiples (learn_turns_deg 0: none). Recognition, and the choice of the
  /// view to update, use the plain crop only. Applies to enlarged crops off the pixel lattice.
  int learn_phase_shifts = 0;
  double learn_turns_deg = 0;
  int learn_turn_steps = 1;
};

/// Keypoints (the paper's SURF points; SIFT by default here).
struct KeypointConfig {
  KeypointType type = KeypointType::kSift;
  int max_keypoints = 400;                ///< strongest responses kept per view
  double sift_contrast_threshold = 0.01;  ///< OpenCV SIFT contrastThreshold
  double sift_edge_threshold = 10;        ///< OpenCV SIFT edgeThreshold
  /// SIFT only: Gaussian blur of the crop before keypoint detection and description (sigma,
  /// crop pixels; 0: none). Off by default: see the appearance README (how well a view matches)
  /// for what 2.0 does to rendered toys, to COIL-20 and to experiment III-A.
  double pre_blur_px = 0;
  int orb_fast_threshold = 10;            ///< OpenCV ORB fastThreshold
  double orb_upscale = 2.0;               ///< ORB runs on the crop enlarged by this factor
  int orb_patch_size = 31;                ///< OpenCV ORB patchSize (and edgeThreshold), pixels of the enlarged crop
};

/// Superpixel colour (the paper's second low-level feature).
struct SuperpixelConfig {
  bool enabled = true;
  int num_superpixels = 80;        ///< requested SEEDS superpixels over the whole crop
  int num_levels = 4;              ///< SEEDS block levels
  int iterations = 4;              ///< SEEDS pixel-level iterations
  double min_mask_fraction = 0.5;  ///< a superpixel is kept when this fraction of it is in the mask
  double min_area_px = 12;         ///< smaller superpixels (crop pixels) are ignored
};

/// Incremental dictionaries: a descriptor farther than the radius from every word becomes a new
/// word. The search index is a logarithmic set of randomised k-d forests (see
/// incremental_dictionary.h).
struct DictionaryConfig {
  double sift_word_radius = 0.42;  ///< RootSIFT L2 distance (unit-norm descriptors)
  double orb_word_radius = 48;     ///< ORB Hamming distance, bits
  double colour_word_radius = 7;   ///< CIELab distance (L in 0..100, a and b in -128..127)
  int linear_block = 128;          ///< words not yet in a k-d forest (scanned linearly) at most
  int trees = 4;                   ///< randomised k-d trees per forest
  /// leaf points examined per forest and query (approximate search); 1024 finds the exact nearest
  /// RootSIFT word for 98.8 % of COIL-20 descriptors, 48 for 67.6 % (BM_DictionaryRecall)
  int max_checks = 1024;
  int leaf_size = 8;               ///< points per k-d leaf
};

/// Mid-features: pairs and triples of neighbouring low-level features with quantised geometry.
struct MidFeatureConfig {
  int keypoint_neighbours = 8;       ///< k nearest keypoints (image distance) paired with each keypoint
  int triple_neighbours = 3;         ///< triples use pairs among this many nearest neighbours
  double max_pair_distance_scale = 12;  ///< neighbours farther than this × keypoint scale are ignored
  int angle_bins = 4;                ///< bins for the neighbour's direction in the keypoint's frame
  int orientation_bins = 2;          ///< bins for the neighbour's orientation relative to the keypoint
  int distance_bins = 2;             ///< log-distance bins (distance / keypoint scale)
  bool colour_pairs = true;          ///< pairs of adjacent superpixels
  bool colour_triples = true;        ///< triangles of mutually adjacent superpixels
  int colour_direction_bins = 4;     ///< bins for the direction between superpixel centroids (image frame)
  bool keypoint_colour_pairs = true; ///< (keypoint word, colour word of the superpixel under it)
};

/// View and entity recognition.
struct RecognitionConfig {
  int query_words = 3;               ///< a query descriptor votes for up to this many nearest words
  double query_word_slack = 1.3;    ///< ... within this factor of its nearest word's distance
  double query_radius_factor = 1.5;  ///< ... and within this factor of the dictionary radius
  bool split_soft_votes = true;      ///< a mid-feature matched by several word combinations shares one vote
  bool sqrt_counts = true;           ///< TF uses the square root of mid-feature counts (burstiness)
  /// Weights of the scoring channels (a view's likelihood is the weighted mean of the channels'
  /// cosines, over the channels the query has features in).
  double keypoint_weight = 1.0;         ///< keypoint pairs and triples
  double keypoint_colour_weight = 0.3;  ///< keypoint-colour pairs
  double colour_weight = 0.1;           ///< colour pairs and triples
  double new_view_likelihood = 0.25; ///< learning updates the best view of the label at or above this
  double unknown_likelihood = 0.015; ///< below this best likelihood the answer is "unknown"
  double same_entity_likelihood = 0.05;  ///< unlabelled learning joins the best entity from here
  int max_results = 10;              ///< ranked views returned
  int min_part_features = 12;        ///< double-check: fewer remaining keypoints+superpixels end the split
  int min_part_seeds = 3;            ///< double-check: an entity needs this many explained keypoints
  /// double-check without a hand mask: the whole region is first seen on a crop this many times
  /// larger than crop.size_px (it holds several entities), before each part gets its own crop
  double connected_crop_scale = 2.0;
  int max_parts = 3;                 ///< double-check: at most this many entities in one region
};

/// Everything the appearance model needs. Immutable once a model is built (it is stored with the
/// model file).
struct AppearanceConfig {
  CropConfig crop;
  KeypointConfig keypoints;
  SuperpixelConfig superpixels;
  DictionaryConfig dictionary;
  MidFeatureConfig mid;
  RecognitionConfig recognition;
  uint64_t seed = 1;  ///< seeds the randomised k-d trees (results are deterministic in it)

  /// Throws macsi::Error naming the first out-of-range field.
  void Validate() const;
};

/// Reads a config from YAML (every key optional; unknown keys are an error). Keys the map does
/// not hold keep their value in `base` (the module's defaults when not given).
AppearanceConfig ReadAppearanceConfig(YamlReader& reader, const AppearanceConfig& base = AppearanceConfig{});
AppearanceConfig LoadAppearanceConfig(const std::filesystem::path& path);
/// The YAML text of a config (every field), readable by ReadAppearanceConfig.
std::string AppearanceConfigToYaml(const AppearanceConfig& config);

}  // namespace macsi::appearance
