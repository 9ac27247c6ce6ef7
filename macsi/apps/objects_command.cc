// `macsi objects`: incremental appearance learning and recognition of objects on image files
// (bench on a dataset folder; learn, recognize, forget and info on a saved model).
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "macsi/apps/commands.h"
#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/common/rgbd_frame.h"
#include "macsi/perception/appearance/appearance_model.h"
#include "macsi/perception/appearance/object_dataset.h"

namespace macsi::apps {

namespace {

namespace fs = std::filesystem;
using appearance::AppearanceConfig;
using appearance::AppearanceInput;
using appearance::AppearanceModel;

AppearanceConfig ResolveConfig(const std::string& config_path, const std::string& features) {
  AppearanceConfig c = config_path.empty() ? AppearanceConfig{} : appearance::LoadAppearanceConfig(config_path);
  if (!features.empty()) c.keypoints.type = appearance::ParseKeypointType(features);
  c.Validate();
  return c;
}

// An image and its mask: the mask file if given, else the alpha channel, else (dark_background)
// the pixels brighter than a black background, else the whole image.
AppearanceInput ReadInput(const std::string& image_path, const std::string& mask_path,
                          const std::string& depth_path, bool dark_background) {
  AppearanceInput in;
  appearance::DatasetImage img{image_path, "", 0, false};
  appearance::ReadDatasetImage(img, dark_background ? appearance::DatasetLayout::kCoil : appearance::DatasetLayout::kFolders,
                               &in.bgr, &in.mask);
  if (!mask_path.empty()) {
    cv::Mat m = cv::imread(mask_path, cv::IMREAD_GRAYSCALE);
    if (m.empty()) Fail("cannot decode mask ", mask_path);
    if (m.size() != in.bgr.size())
      Fail("mask ", mask_path, " is ", m.cols, "x", m.rows, " but image ", image_path, " is ", in.bgr.cols,
           "x", in.bgr.rows);
    in.mask = m > 0;
  }
  if (!depth_path.empty()) in.depth = ReadDepthPng(depth_path);
  return in;
}

nlohmann::json RecognitionJson(const appearance::Recognition& r) {
  nlohmann::json views = nlohmann::json::array();
  for (const auto& v : r.views)
    views.push_back({{"view", v.view}, {"entity", v.entity}, {"label", v.label},
                     {"likelihood", v.likelihood}, {"label_views", v.label_views}});
  nlohmann::json entities = nlohmann::json::array();
  for (const auto& e : r.entities)
    entities.push_back({{"entity", e.entity}, {"label", e.label}, {"likelihood", e.likelihood}, {"views", e.views}});
  return {{"unknown", r.unknown}, {"label", r.unknown ? "unknown" : r.BestLabel()}, {"views", views},
          {"entities", entities}, {"keypoints", r.keypoints}, {"superpixels", r.superpixels},
          {"mid_features", r.mid_features}, {"known_mid_features", r.known_mid_features}};
}

nlohmann::json StatsJson(const AppearanceModel& m) {
  const appearance::ModelStats s = m.Stats();
  nlohmann::json labels = nlohmann::json::object();
  for (const std::string& l : m.Labels()) labels[l] = m.ViewsOfLabel(l);
  return {{"views", s.views}, {"entities", s.entities}, {"keypoint_words", s.keypoint_words},
          {"colour_words", s.colour_words}, {"mid_words", s.mid_words},
          {"learned_keypoint_descriptors", s.learned_keypoint_descriptors},
          {"keypoint_words_per_descriptor", s.keypoint_word_ratio()}, {"memory_bytes", s.memory_bytes},
          {"labels", labels}, {"features", appearance::KeypointTypeName(m.config().keypoints.type)}};
}

void AddBench(CLI::App& objects) {
  struct Opts {
    std::string dataset, layout = "coil", features, config, out;
    int train_every = 9, max_objects = 0, threads = 1, holdout = 0;
    double degrees_per_view = 5;
    bool quiet = false, details = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = objects.add_subcommand(
      "bench", "Learn a dataset's training views one object at a time, recognise the others, print JSON");
  cmd->add_option("--dataset", o->dataset, "Dataset folder")->required();
  cmd->add_option("--layout", o->layout, "coil (objN__A.png) or folders (one subfolder per object)")
      ->capture_default_str();
  cmd->add_option("--train-every", o->train_every, "A view trains when its index % K == 0")->capture_default_str();
  cmd->add_option("--features", o->features, "Keypoints: sift (default) or orb");
  cmd->add_option("--config", o->config, "Appearance config YAML (defaults otherwise)");
  cmd->add_option("--out", o->out, "Write the JSON figures here")->required();
  cmd->add_option("--max-objects", o->max_objects, "Use only the first N objects (0 = all)");
  cmd->add_option("--threads", o->threads, "OpenCV threads (1 = the one-core figures)")->capture_default_str();
  cmd->add_option("--degrees-per-view", o->degrees_per_view, "coil: degrees between view indices")
      ->capture_default_str();
  cmd->add_option("--holdout-objects", o->holdout,
                  "Never learn the last N objects; their views measure rejection (right answer: unknown)")
      ->capture_default_str();
  cmd->add_flag("--details", o->details, "Keep every test image's ranked views in the JSON (answers)");
  cmd->add_flag("--quiet", o->quiet, "Do not print the JSON");
  cmd->callback([o] {
    cv::setNumThreads(o->threads);
    const AppearanceConfig config = ResolveConfig(o->config, o->features);
    const appearance::ObjectDataset ds = appearance::ListObjectDataset(
        o->dataset, appearance::ParseDatasetLayout(o->layout), o->train_every, o->max_objects);
    appearance::BenchOptions options;
    options.degrees_per_view = o->degrees_per_view;
    options.holdout_objects = o->holdout;
    options.details = o->details;
    const appearance::BenchResult r = appearance::RunObjectBench(ds, config, options);
    nlohmann::json j = appearance::BenchResultToJson(r);
    j["dataset"] = o->dataset;
    j["layout"] = o->layout;
    j["train_every"] = o->train_every;
    j["objects"] = ds.labels.size();
    j["features"] = appearance::KeypointTypeName(config.keypoints.type);
    j["threads"] = o->threads;
    j["config"] = appearance::AppearanceConfigToYaml(config);
    const std::string text = j.dump(2) + "\n";
    WriteFileAtomic(o->out, text);
    if (!o->quiet) {
      nlohmann::json shown = j;
      shown.erase("config");
      shown.erase("answers");
      std::fputs(shown.dump(2).c_str(), stdout);
      std::fputs("\n", stdout);
    }
  });
}

void AddLearn(CLI::App& objects) {
  struct Opts {
    std::string model, label, mask, depth, features, config;
    std::vector<std::string> images;
    bool dark = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = objects.add_subcommand("learn", "Learn views of a labelled object into a model file (created if absent)");
  cmd->add_option("--model", o->model, "Model file")->required();
  cmd->add_option("--label", o->label, "Object label")->required();
  cmd->add_option("--image", o->images, "Image file(s) of the object")->required();
  cmd->add_option("--mask", o->mask, "Mask image (nonzero = object) for a single --image");
  cmd->add_option("--depth", o->depth, "Depth PNG in millimetres for a single --image");
  cmd->add_option("--features", o->features, "New model only: sift (default) or orb");
  cmd->add_option("--config", o->config, "New model only: appearance config YAML");
  cmd->add_flag("--dark-background", o->dark, "Without a mask or alpha: the object is what is brighter than black");
  cmd->callback([o] {
    if ((!o->mask.empty() || !o->depth.empty()) && o->images.size() != 1)
      Fail("--mask and --depth go with exactly one --image");
    const bool exists = fs::exists(o->model);
    if (exists && (!o->features.empty() || !o->config.empty()))
      Fail("model ", o->model, " exists: its stored config is used, drop --features/--config");
    AppearanceModel model = exists ? AppearanceModel::Load(o->model) : AppearanceModel(ResolveConfig(o->config, o->features));
    nlohmann::json learned = nlohmann::json::array();
    for (const std::string& image : o->images) {
      const auto out = model.Learn(ReadInput(image, o->mask, o->depth, o->dark), o->label);
      learned.push_back({{"image", image}, {"learned", out.learned}, {"view", out.view},
                         {"new_view", out.new_view}, {"likelihood_before", out.likelihood},
                         {"new_keypoint_words", out.new_keypoint_words}});
    }
    model.Save(o->model);
    std::puts(nlohmann::json({{"learned", learned}, {"model", StatsJson(model)}}).dump(2).c_str());
  });
}

void AddRecognize(CLI::App& objects) {
  struct Opts {
    std::string model, mask, depth;
    std::vector<std::string> images;
    bool dark = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = objects.add_subcommand("recognize", "Rank the known views for image(s); never changes the model");
  cmd->add_option("--model", o->model, "Model file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--image", o->images, "Image file(s)")->required();
  cmd->add_option("--mask", o->mask, "Mask image for a single --image");
  cmd->add_option("--depth", o->depth, "Depth PNG in millimetres for a single --image");
  cmd->add_flag("--dark-background", o->dark, "Without a mask or alpha: the object is what is brighter than black");
  cmd->callback([o] {
    if ((!o->mask.empty() || !o->depth.empty()) && o->images.size() != 1)
      Fail("--mask and --depth go with exactly one --image");
    const AppearanceModel model = AppearanceModel::Load(o->model);
    nlohmann::json out = nlohmann::json::array();
    for (const std::string& image : o->images) {
      nlohmann::json r = RecognitionJson(model.Recognize(ReadInput(image, o->mask, o->depth, o->dark)));
      r["image"] = image;
      out.push_back(r);
    }
    std::puts(out.dump(2).c_str());
  });
}

void AddForget(CLI::App& objects) {
  struct Opts {
    std::string model, label;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = objects.add_subcommand("forget", "Remove an object and its views from a model file");
  cmd->add_option("--model", o->model, "Model file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--label", o->label, "Object label")->required();
  cmd->callback([o] {
    AppearanceModel model = AppearanceModel::Load(o->model);
    if (!model.Forget(o->label)) Fail("model ", o->model, " knows no object labelled '", o->label, "'");
    model.Save(o->model);
    std::puts(StatsJson(model).dump(2).c_str());
  });
}

void AddInfo(CLI::App& objects) {
  auto model_path = std::make_shared<std::string>();
  auto* cmd = objects.add_subcommand("info", "Print the sizes and labels of a model file");
  cmd->add_option("--model", *model_path, "Model file")->required()->check(CLI::ExistingFile);
  cmd->callback([model_path] { std::puts(StatsJson(AppearanceModel::Load(*model_path)).dump(2).c_str()); });
}

}  // namespace

void AddObjectsCommand(CLI::App& app) {
  auto* objects = app.add_subcommand("objects", "Appearance learning and recognition of objects on image files");
  objects->require_subcommand(1);
  AddBench(*objects);
  AddLearn(*objects);
  AddRecognize(*objects);
  AddForget(*objects);
  AddInfo(*objects);
}

}  // namespace macsi::apps
