#pragma once
/// Folders of object images for learning and recognition benchmarks, and the benchmark protocol:
/// learn incrementally, one object at a time, from the training views, then recognise every
/// other view (the labels serve only to name what is learned and to score the answers).
///
/// Layouts:
///  - coil: files objN__A.png (COIL-20/100: object N, turntable view A, A×5 degrees for COIL-20);
///    a view trains when A % train_every == 0;
///  - folders: one subfolder per object; either with train/ and test/ subfolders, or flat, in
///    which case the i-th image (sorted by name) trains when i % train_every == 0.
/// Masks: the alpha channel when there is one; otherwise, for coil, the pixels brighter than
/// the black background; otherwise the whole image.

#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "macsi/perception/appearance/appearance_config.h"
#include "macsi/perception/appearance/low_level_features.h"

namespace macsi::appearance {

enum class DatasetLayout { kCoil, kFolders };
/// "coil" or "folders"; throws macsi::Error otherwise.
DatasetLayout ParseDatasetLayout(const std::string& name);

struct DatasetImage {
  std::filesystem::path path;
  std::string label;   ///< object name (coil: "objN"; folders: the subfolder name)
  int view_index = -1; ///< coil: A in objN__A.png; folders: position in the object's list
  bool train = false;
};

struct ObjectDataset {
  DatasetLayout layout = DatasetLayout::kCoil;
  int train_every = 9;
  std::vector<DatasetImage> images;  ///< grouped by object (objects in natural order), views in order
  std::vector<std::string> labels;   ///< objects in learning order
};

/// Lists a dataset; throws macsi::Error when the folder is missing or holds no image.
/// max_objects > 0 keeps only the first objects (for quick checks).
ObjectDataset ListObjectDataset(const std::filesystem::path& dir, DatasetLayout layout, int train_every,
                                int max_objects = 0);

/// Reads an image (grey or colour) and its object mask per the rules above; bgr is CV_8UC3 or
/// CV_8UC1. Throws macsi::Error when the file cannot be decoded.
void ReadDatasetImage(const DatasetImage& image, DatasetLayout layout, cv::Mat* bgr, cv::Mat* mask);

/// The mask of an object on a black background: pixels above threshold, holes filled.
cv::Mat DarkBackgroundMask(const cv::Mat& image, int threshold = 10);

/// Options of the benchmark protocol.
struct BenchOptions {
  double degrees_per_view = 5.0;  ///< coil: degrees between consecutive view indices (COIL-20: 5)
  /// The last holdout_objects objects are never learned: their views test rejection (the right
  /// answer is "unknown") and are scored apart from the closed-set figures.
  int holdout_objects = 0;
  bool details = false;  ///< keep every test image's ranked answer in BenchResult::answers
};

/// Figures of one benchmark run.
struct BenchResult {
  double accuracy = 0;             ///< right answers / test images ("unknown" is wrong)
  double closed_set_accuracy = 0;  ///< the same when the best entity is always taken (no rejection)
  double macro_f1 = 0;
  std::vector<std::pair<std::string, double>> per_object_f1;
  double unknown_rate = 0;
  double ms_per_recognition = 0;  ///< median wall time of one Recognize (features to vote), ms
  double cpu_ms_per_recognition = 0;  ///< median CPU time of the same, ms (robust to a busy machine)
  double ms_per_learn = 0;        ///< median wall time of one Learn, ms
  int train_images = 0;
  int test_images = 0;
  int views = 0;
  uint32_t keypoint_words = 0, colour_words = 0, mid_words = 0;
  uint64_t learned_keypoint_descriptors = 0;
  double words_per_descriptor = 0;  ///< keypoint words / keypoint descriptors learned
  size_t memory_bytes = 0;
  double bytes_per_view = 0;
  /// coil: (angular distance to the nearest trained view in degrees, test images, accuracy)
  std::vector<std::tuple<int, int, double>> accuracy_by_angle;
  /// Best likelihood quantiles (10, 50, 90 %) of right answers, wrong answers and held-out views.
  std::vector<double> likelihood_right, likelihood_wrong, likelihood_holdout;
  int holdout_images = 0;
  double holdout_rejection = 0;  ///< fraction of held-out views answered "unknown"
  struct Error {
    std::string image, answer;
    double likelihood = 0;
  };
  std::vector<Error> errors;  ///< each closed-set error
  struct Answer {
    std::string image, truth;
    bool holdout = false;
    std::vector<std::pair<std::string, double>> views;  ///< ranked (label, likelihood)
    double known_mid_fraction = 0;  ///< the query's mid-features whose word is known
  };
  std::vector<Answer> answers;  ///< with BenchOptions::details
};

/// One image of a benchmark: what to learn or recognise, and its truth (for scoring only).
struct BenchSample {
  std::string name;   ///< for reports (e.g. the file name)
  std::string label;  ///< the object's label
  bool train = false;
  double angle_deg = std::numeric_limits<double>::quiet_NaN();  ///< turntable angle, degrees, when known
  std::function<AppearanceInput()> load;  ///< produces the image and mask (called when needed)
};

/// The protocol on any samples (image folders, simulator renders): learns the training samples
/// with a fresh model of config, one object at a time in the order of labels, then recognises
/// every other sample (each recognition is const and happens after all learning). The accuracy
/// against angular distance is filled for samples with an angle.
BenchResult RunBench(const std::vector<BenchSample>& samples, const std::vector<std::string>& labels,
                     const AppearanceConfig& config, const BenchOptions& options = {});

/// The samples of a listed dataset (coil angles from BenchOptions::degrees_per_view).
std::vector<BenchSample> DatasetSamples(const ObjectDataset& dataset, double degrees_per_view);

/// RunBench on a listed dataset.
BenchResult RunObjectBench(const ObjectDataset& dataset, const AppearanceConfig& config,
                           const BenchOptions& options = {});

nlohmann::json BenchResultToJson(const BenchResult& result);

}  // namespace macsi::appearance
