#include "macsi/perception/appearance/object_dataset.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <regex>

#include <time.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "macsi/common/error.h"
#include "macsi/perception/appearance/appearance_model.h"

namespace macsi::appearance {

namespace fs = std::filesystem;

namespace {

bool IsImage(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".ppm" ||
         ext == ".pgm" || ext == ".tif" || ext == ".tiff";
}

std::vector<fs::path> ImagesIn(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && IsImage(e.path())) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// CPU time of the calling thread, milliseconds (wall time suffers when other processes share the cores).
double ThreadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

std::vector<double> Quantiles(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))]; };
  return {at(0.1), at(0.5), at(0.9)};
}

}  // namespace

DatasetLayout ParseDatasetLayout(const std::string& name) {
  if (name == "coil") return DatasetLayout::kCoil;
  if (name == "folders") return DatasetLayout::kFolders;
  Fail("unknown dataset layout '", name, "' (expected coil or folders)");
}

ObjectDataset ListObjectDataset(const fs::path& dir, DatasetLayout layout, int train_every,
                                int max_objects) {
  if (train_every < 1) Fail("train-every must be >= 1, got ", train_every);
  if (!fs::is_directory(dir)) Fail("dataset folder ", dir.string(), " does not exist");
  ObjectDataset ds;
  ds.layout = layout;
  ds.train_every = train_every;
  if (layout == DatasetLayout::kCoil) {
    const std::regex name(R"(obj(\d+)__(\d+)\.png)");
    std::map<int, std::map<int, fs::path>> by_object;
    for (const fs::path& p : ImagesIn(dir)) {
      std::smatch m;
      const std::string file = p.filename().string();
      if (std::regex_match(file, m, name)) by_object[std::stoi(m[1])][std::stoi(m[2])] = p;
    }
    for (const auto& [obj, views] : by_object) {
      if (max_objects > 0 && static_cast<int>(ds.labels.size()) >= max_objects) break;
      const std::string label = "obj" + std::to_string(obj);
      ds.labels.push_back(label);
      for (const auto& [a, p] : views) ds.images.push_back({p, label, a, a % train_every == 0});
    }
  } else {
    std::vector<fs::path> objects;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_directory()) objects.push_back(e.path());
    std::sort(objects.begin(), objects.end());
    for (const fs::path& o : objects) {
      if (max_objects > 0 && static_cast<int>(ds.labels.size()) >= max_objects) break;
      const std::string label = o.filename().string();
      const bool split = fs::is_directory(o / "train") && fs::is_directory(o / "test");
      std::vector<DatasetImage> imgs;
      if (split) {
        int i = 0;
        for (const fs::path& p : ImagesIn(o / "train")) imgs.push_back({p, label, i++, true});
        for (const fs::path& p : ImagesIn(o / "test")) imgs.push_back({p, label, i++, false});
      } else {
        int i = 0;
        for (const fs::path& p : ImagesIn(o)) {
          imgs.push_back({p, label, i, i % train_every == 0});
          ++i;
        }
      }
      if (imgs.empty()) continue;
      ds.labels.push_back(label);
      ds.images.insert(ds.images.end(), imgs.begin(), imgs.end());
    }
  }
  if (ds.images.empty())
    Fail("dataset folder ", dir.string(), " holds no image in the ",
         layout == DatasetLayout::kCoil ? "coil (objN__A.png)" : "folders", " layout");
  return ds;
}

cv::Mat DarkBackgroundMask(const cv::Mat& image, int threshold) {
  cv::Mat grey;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else grey = image;
  cv::Mat mask = grey > threshold;
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
  // fill holes: what the border cannot reach through the background belongs to the object
  cv::Mat outside = mask.clone();
  cv::copyMakeBorder(outside, outside, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::floodFill(outside, cv::Point(0, 0), cv::Scalar(255));
  cv::Mat holes = outside(cv::Rect(1, 1, mask.cols, mask.rows)) == 0;
  return mask | holes;
}

void ReadDatasetImage(const DatasetImage& image, DatasetLayout layout, cv::Mat* bgr, cv::Mat* mask) {
  cv::Mat raw = cv::imread(image.path.string(), cv::IMREAD_UNCHANGED);
  if (raw.empty()) Fail("cannot decode image ", image.path.string());
  if (raw.depth() != CV_8U) {
    cv::Mat tmp;
    raw.convertTo(tmp, CV_8U, raw.depth() == CV_16U ? 1.0 / 257.0 : 1.0);
    raw = tmp;
  }
  mask->release();
  if (raw.channels() == 4) {
    cv::Mat ch[4];
    cv::split(raw, ch);
    *mask = ch[3] > 127;
    cv::cvtColor(raw, *bgr, cv::COLOR_BGRA2BGR);
  } else if (raw.channels() == 1 || raw.channels() == 3) {
    *bgr = raw;
  } else {
    Fail("image ", image.path.string(), " has ", raw.channels(), " channels (expected 1, 3 or 4)");
  }
  if (mask->empty() && layout == DatasetLayout::kCoil) *mask = DarkBackgroundMask(*bgr);
}

std::vector<BenchSample> DatasetSamples(const ObjectDataset& ds, double degrees_per_view) {
  std::vector<BenchSample> out;
  for (const DatasetImage& img : ds.images) {
    BenchSample s;
    s.name = img.path.filename().string();
    s.label = img.label;
    s.train = img.train;
    if (ds.layout == DatasetLayout::kCoil) s.angle_deg = img.view_index * degrees_per_view;
    s.load = [img, layout = ds.layout] {
      AppearanceInput in;
      ReadDatasetImage(img, layout, &in.bgr, &in.mask);
      return in;
    };
    out.push_back(std::move(s));
  }
  return out;
}

BenchResult RunObjectBench(const ObjectDataset& ds, const AppearanceConfig& config, const BenchOptions& options) {
  return RunBench(DatasetSamples(ds, options.degrees_per_view), ds.labels, config, options);
}

BenchResult RunBench(const std::vector<BenchSample>& samples, const std::vector<std::string>& labels,
                     const AppearanceConfig& config, const BenchOptions& options) {
  using Clock = std::chrono::steady_clock;
  if (options.holdout_objects < 0 || options.holdout_objects >= static_cast<int>(labels.size()))
    Fail("holdout objects must be in [0, ", labels.size() - 1, "], got ", options.holdout_objects);
  const std::vector<std::string> learned(labels.begin(), labels.end() - options.holdout_objects);
  auto is_learned = [&](const std::string& label) {
    return std::find(learned.begin(), learned.end(), label) != learned.end();
  };
  AppearanceModel model(config);
  BenchResult r;
  std::vector<double> learn_ms, recog_ms, recog_cpu_ms, right, wrong, holdout;
  int rejected = 0;

  // learning, one object at a time
  std::map<std::string, std::vector<double>> trained_angles;
  for (const std::string& label : learned) {
    for (const BenchSample& sample : samples) {
      if (!sample.train || sample.label != label) continue;
      const AppearanceInput input = sample.load();
      const auto t0 = Clock::now();
      model.Learn(input, sample.label);
      learn_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      if (std::isfinite(sample.angle_deg)) trained_angles[label].push_back(sample.angle_deg);
      ++r.train_images;
    }
  }

  // recognition of every other sample
  std::map<std::string, int> tp, fp, fn;
  std::map<int, std::pair<int, int>> by_angle;  // degrees -> (correct, total)
  int correct = 0, closed_correct = 0, unknown = 0;
  for (const BenchSample& sample : samples) {
    if (sample.train && is_learned(sample.label)) continue;
    const AppearanceInput input = sample.load();
    const auto t0 = Clock::now();
    const double c0 = ThreadCpuMs();
    const Recognition rec = model.Recognize(input);
    recog_cpu_ms.push_back(ThreadCpuMs() - c0);
    recog_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    const std::string answer = rec.BestLabel();
    if (options.details) {
      BenchResult::Answer a{sample.name, sample.label, !is_learned(sample.label), {}};
      for (const ViewMatch& v : rec.views) a.views.push_back({v.label, v.likelihood});
      a.known_mid_fraction = rec.mid_features ? double(rec.known_mid_features) / rec.mid_features : 0;
      r.answers.push_back(std::move(a));
    }
    if (!is_learned(sample.label)) {
      ++r.holdout_images;
      rejected += answer.empty();
      holdout.push_back(rec.BestLikelihood());
      continue;
    }
    ++r.test_images;
    const bool ok = answer == sample.label;
    closed_correct += !rec.entities.empty() && rec.entities[0].label == sample.label;
    (ok ? right : wrong).push_back(rec.BestLikelihood());
    if (ok) {
      ++correct;
      ++tp[sample.label];
    } else {
      ++fn[sample.label];
      if (answer.empty()) ++unknown;
      else ++fp[answer];
      r.errors.push_back({sample.name, answer.empty() ? "unknown" : answer, rec.BestLikelihood()});
    }
    const auto trained = trained_angles.find(sample.label);
    if (std::isfinite(sample.angle_deg) && trained != trained_angles.end()) {
      double best = 360;
      for (double t : trained->second) {
        const double d = std::fmod(std::abs(sample.angle_deg - t), 360.0);
        best = std::min(best, std::min(d, 360.0 - d));
      }
      const int deg = static_cast<int>(std::lround(best));
      by_angle[deg].second += 1;
      by_angle[deg].first += ok;
    }
  }

  r.accuracy = r.test_images ? double(correct) / r.test_images : 0;
  r.closed_set_accuracy = r.test_images ? double(closed_correct) / r.test_images : 0;
  r.unknown_rate = r.test_images ? double(unknown) / r.test_images : 0;
  double f1_sum = 0;
  for (const std::string& label : learned) {
    const double p = tp[label] + fp[label] ? double(tp[label]) / (tp[label] + fp[label]) : 0;
    const double q = tp[label] + fn[label] ? double(tp[label]) / (tp[label] + fn[label]) : 0;
    const double f1 = p + q > 0 ? 2 * p * q / (p + q) : 0;
    r.per_object_f1.push_back({label, f1});
    f1_sum += f1;
  }
  r.macro_f1 = learned.empty() ? 0 : f1_sum / learned.size();
  r.likelihood_right = Quantiles(right);
  r.likelihood_wrong = Quantiles(wrong);
  r.likelihood_holdout = Quantiles(holdout);
  r.holdout_rejection = r.holdout_images ? double(rejected) / r.holdout_images : 0;
  r.ms_per_recognition = Median(recog_ms);
  r.cpu_ms_per_recognition = Median(recog_cpu_ms);
  r.ms_per_learn = Median(learn_ms);
  for (const auto& [deg, ct] : by_angle)
    r.accuracy_by_angle.push_back({deg, ct.second, double(ct.first) / ct.second});

  const ModelStats s = model.Stats();
  r.views = s.views;
  r.keypoint_words = s.keypoint_words;
  r.colour_words = s.colour_words;
  r.mid_words = s.mid_words;
  r.learned_keypoint_descriptors = s.learned_keypoint_descriptors;
  r.words_per_descriptor = s.keypoint_word_ratio();
  r.memory_bytes = s.memory_bytes;
  r.bytes_per_view = s.views ? double(s.memory_bytes) / s.views : 0;
  return r;
}

nlohmann::json BenchResultToJson(const BenchResult& r) {
  nlohmann::json j;
  j["accuracy"] = r.accuracy;
  j["closed_set_accuracy"] = r.closed_set_accuracy;
  j["macro_f1"] = r.macro_f1;
  nlohmann::json per = nlohmann::json::object();
  for (const auto& [label, f1] : r.per_object_f1) per[label] = f1;
  j["per_object_f1"] = per;
  j["unknown_rate"] = r.unknown_rate;
  j["ms_per_recognition"] = r.ms_per_recognition;
  j["cpu_ms_per_recognition"] = r.cpu_ms_per_recognition;
  j["ms_per_learn"] = r.ms_per_learn;
  j["train_images"] = r.train_images;
  j["test_images"] = r.test_images;
  j["views"] = r.views;
  j["words"] = {{"keypoint", r.keypoint_words}, {"colour", r.colour_words}, {"mid", r.mid_words},
                {"total", r.keypoint_words + r.colour_words + r.mid_words}};
  j["learned_keypoint_descriptors"] = r.learned_keypoint_descriptors;
  j["keypoint_words_per_descriptor"] = r.words_per_descriptor;
  j["memory_bytes"] = r.memory_bytes;
  j["memory_bytes_per_view"] = r.bytes_per_view;
  if (!r.accuracy_by_angle.empty()) {
    nlohmann::json curve = nlohmann::json::array();
    for (const auto& [deg, n, acc] : r.accuracy_by_angle)
      curve.push_back({{"degrees", deg}, {"images", n}, {"accuracy", acc}});
    j["accuracy_by_angular_distance"] = curve;
  }
  j["likelihood_quantiles_10_50_90"] = {{"right", r.likelihood_right}, {"wrong", r.likelihood_wrong}};
  if (r.holdout_images > 0) {
    j["likelihood_quantiles_10_50_90"]["holdout"] = r.likelihood_holdout;
    j["holdout_images"] = r.holdout_images;
    j["holdout_rejection"] = r.holdout_rejection;
  }
  nlohmann::json errors = nlohmann::json::array();
  for (const auto& e : r.errors)
    errors.push_back({{"image", e.image}, {"answer", e.answer}, {"likelihood", e.likelihood}});
  j["errors"] = errors;
  if (!r.answers.empty()) {
    nlohmann::json answers = nlohmann::json::array();
    for (const auto& a : r.answers) {
      nlohmann::json views = nlohmann::json::array();
      for (const auto& [label, p] : a.views) views.push_back({label, p});
      answers.push_back({{"image", a.image}, {"truth", a.truth}, {"holdout", a.holdout}, {"views", views},
                         {"known_mid_fraction", a.known_mid_fraction}});
    }
    j["answers"] = answers;
  }
  return j;
}

}  // namespace macsi::appearance
