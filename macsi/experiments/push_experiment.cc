#include "macsi/experiments/push_experiment.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <utility>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/common/random.h"
#include "macsi/common/time_observer.h"
#include "macsi/common/yaml_reader.h"
#include "macsi/experiments/parallel.h"
#include "macsi/experiments/progress.h"
#include "macsi/experiments/run_files.h"
#include "macsi/perception/appearance/appearance_model.h"

namespace macsi::experiments {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- configuration ----

caregiver::CaregiverConfig PushExperimentConfig::DefaultCaregiver() {
  caregiver::CaregiverConfig c;
  // The overhead sensor sees the table up to y = 0.62 m at x = 0.37 m: an object set down at
  // y <= -0.03 m and rolling 0.5 m to the left stays in view with its whole width. Farther
  // from the robot than the default box, a toy that rolled left stays clear (in the image) of
  // the robot's resting left hand.
  c.place_x_min = 0.37;
  c.place_x_max = 0.45;
  c.place_y_min = -0.13;
  c.place_y_max = -0.03;
  return c;
}

appearance::AppearanceConfig PushExperimentConfig::DefaultAppearance() {
  appearance::AppearanceConfig c;
  c.recognition.new_view_likelihood = 0.10;
  // the study asks whether a push changed the main view: a view also holds the crop sampled
  // half a pixel off and turned by up to ±90 degrees, so that a toy slid or turned a little
  // by the push still matches it (docs/results/experiment_iiia.md, "Views that hold their
  // samplings"; set on the held-out seeds)
  c.crop.learn_phase_shifts = 3;
  c.crop.learn_turns_deg = 15;
  c.crop.learn_turn_steps = 6;
  return c;
}

void PushExperimentConfig::Validate() const {
  if (trials < 1) Fail("push experiment config: trials must be >= 1, not ", trials);
  if (!(stroke_m > 0 && stroke_m < 0.15))
    Fail("push experiment config: stroke_m must be in (0, 0.15) m (a box moves about the stroke), not ", stroke_m);
  if (!(speed_m_s > 0)) Fail("push experiment config: speed_m_s must be positive");
  if (!(ramp_s >= 0 && ramp_s <= 0.5)) Fail("push experiment config: ramp_s must be in [0, 0.5] s, not ", ramp_s);
  if (!(start_clearance_m > 0.02)) Fail("push experiment config: start_clearance_m must exceed the paddle's half thickness (0.02 m)");
  if (!(still_period_s > 0) || still_checks < 1 || still_max_pixels < 0 || !(still_timeout_s > 0))
    Fail("push experiment config: inconsistent stillness settings");
  if (max_presents < 1) Fail("push experiment config: max_presents must be >= 1");
  if (main_view != "learned" && main_view != "best_known")
    Fail("push experiment config: main_view must be learned or best_known, not '", main_view, "'");
  if (!(rolling.axis_m < rolling.free_m)) Fail("push experiment config: rolling thresholds must have axis_m < free_m");
  std::map<std::string, int> seen;
  for (const auto& o : objects)
    if (++seen[o] > 1) Fail("push experiment config: object '", o, "' is listed twice");
  caregiver.Validate();
}

PushExperimentConfig ReadPushExperimentConfig(const fs::path& path) {
  PushExperimentConfig c;
  YamlReader r(LoadYamlFile(path), path.string());
  r.Read("objects", &c.objects);
  r.Read("trials", &c.trials);
  r.Read("seed", &c.seed);
  r.Read("stroke_m", &c.stroke_m);
  r.Read("speed_m_s", &c.speed_m_s);
  r.Read("ramp_s", &c.ramp_s);
  r.Read("start_clearance_m", &c.start_clearance_m);
  r.Read("still_period_s", &c.still_period_s);
  r.Read("still_grey_levels", &c.still_grey_levels);
  r.Read("still_max_pixels", &c.still_max_pixels);
  r.Read("still_checks", &c.still_checks);
  r.Read("still_timeout_s", &c.still_timeout_s);
  r.Read("max_presents", &c.max_presents);
  r.Read("main_view", &c.main_view);
  r.Read("rolling_free_m", &c.rolling.free_m);
  r.Read("rolling_axis_m", &c.rolling.axis_m);
  r.Section("caregiver", [&](YamlReader& sub) { c.caregiver.Read(sub); });
  r.Section("action", [&](YamlReader& sub) { c.action.Read(sub); });
  r.Section("body", [&](YamlReader& sub) { c.body.Read(sub); });
  // on top of the experiment's appearance defaults (its new-view likelihood included)
  r.Section("appearance", [&](YamlReader& sub) { c.appearance = appearance::ReadAppearanceConfig(sub, c.appearance); });
  r.Finish();
  return c;
}

json ToJson(const PushExperimentConfig& c) {
  json j;
  j["objects"] = c.objects;
  j["trials"] = c.trials;
  j["seed"] = c.seed;
  j["action"] = "push_left";
  j["arm"] = "right";
  j["stroke_m"] = c.stroke_m;
  j["speed_m_s"] = c.speed_m_s;
  j["ramp_s"] = c.ramp_s;
  j["start_clearance_m"] = c.start_clearance_m;
  j["still"] = {{"period_s", c.still_period_s}, {"grey_levels", c.still_grey_levels},
                {"max_pixels", c.still_max_pixels}, {"checks", c.still_checks}, {"timeout_s", c.still_timeout_s}};
  j["max_presents"] = c.max_presents;
  j["main_view"] = c.main_view;
  j["rolling_thresholds_m"] = {{"free", c.rolling.free_m}, {"axis", c.rolling.axis_m}};
  j["caregiver"] = {{"teacher", caregiver::TeacherProfileName(c.caregiver.teacher)},
                    {"place_box_m", {c.caregiver.place_x_min, c.caregiver.place_x_max, c.caregiver.place_y_min,
                                     c.caregiver.place_y_max}}};
  j["appearance"] = appearance::AppearanceConfigToYaml(c.appearance);
  return j;
}

// ---- one object's pushes ----

namespace {

/// Where two configs (as JSON) first differ, as a dotted key ("caregiver.teacher"), so that a
/// refusal to resume with another configuration names what differs; "" when they are equal.
std::string FirstDifference(const json& a, const json& b, const std::string& prefix = "") {
  if (!a.is_object() || !b.is_object()) return a == b ? "" : (prefix.empty() ? "the whole config" : prefix);
  std::set<std::string> keys;
  for (const auto& [k, v] : a.items()) keys.insert(k);
  for (const auto& [k, v] : b.items()) keys.insert(k);
  for (const std::string& k : keys) {
    const std::string path = prefix.empty() ? k : prefix + "." + k;
    if (!a.contains(k) || !b.contains(k)) return path;
    if (a[k] != b[k]) return FirstDifference(a[k], b[k], path);
  }
  return "";
}

json VecJson(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }
Vec3 JsonVec(const json& j) { return Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()); }

cv::Mat Grey(const RgbdFrame& f) {
  cv::Mat g;
  cv::cvtColor(f.bgr, g, cv::COLOR_BGR2GRAY);
  return g;
}

// Steps the world until the overhead view stops changing (the robot's own criterion: pixels
// only); returns the simulated time waited, s.
double WaitUntilStill(sim::World& world, const PushExperimentConfig& c) {
  cv::Mat previous = Grey(world.Render(sim::kOverheadCamera, false));
  double waited = 0;
  int still = 0;
  while (waited < c.still_timeout_s) {
    const double t0 = world.time();
    world.StepFor(c.still_period_s);
    waited += world.time() - t0;
    cv::Mat grey = Grey(world.Render(sim::kOverheadCamera, false));
    cv::Mat diff;
    cv::absdiff(grey, previous, diff);
    const int changed = cv::countNonZero(diff > c.still_grey_levels);
    previous = grey;
    still = changed <= c.still_max_pixels ? still + 1 : 0;
    if (still >= c.still_checks) break;
  }
  return waited;
}

// The object's right edge (smallest y, robot frame) from its visible surface points: a low
// percentile, so that a few noisy pixels do not move it.
double RightEdgeY(const std::vector<Vec3>& points, const ObjectCandidate& o) {
  std::vector<double> ys;
  ys.reserve(points.size());
  for (const Vec3& p : points) ys.push_back(p.y());
  if (ys.empty()) return o.centroid_robot.y();
  const size_t i = ys.size() / 50;
  std::nth_element(ys.begin(), ys.begin() + i, ys.end());
  return ys[i];
}

// The still look's segments of a frame, each apart, wherever they lie (no box, no hands set
// aside, none too small), with what tells which touch which.
struct Parts {
  StillScene scene;
  MaskProximity near;
  bool Touch(int i, int j) const { return near.Touch(i, j); }
};

Parts SegmentParts(const RgbdFrame& frame, const StillSceneConfig& config) {
  StillSceneConfig apart = config;
  apart.merge_gap_px = 0;
  apart.min_area_px = 0;
  apart.hand_exclusion_m = 0;
  const double inf = std::numeric_limits<double>::infinity();
  apart.x_min = apart.y_min = -inf;
  apart.x_max = apart.y_max = inf;
  Parts p;
  p.scene = ObserveStillScene(frame, nullptr, {}, apart);
  std::vector<cv::Mat> masks;
  std::vector<cv::Rect> boxes;
  for (const ObjectCandidate& o : p.scene.objects) {
    masks.push_back(o.mask);
    boxes.push_back(o.box);
  }
  p.near = MaskProximity(std::move(masks), std::move(boxes), std::max(config.merge_gap_px, 1));
  return p;
}

// Inside the box where the robot looks, outside it, or the robot's own.
enum class PartKind : uint8_t { kInside, kOutside, kRobot };

// The robot's own parts: the hands (centroid within hand_exclusion_m of a hand), the forearms
// (outside the box, touching a hand), the parts mostly within `self` and those whose centroid
// lies above body_min_z_m (the head, which turns with the robot's gaze, and the upper torso).
std::vector<PartKind> ClassifyParts(const Parts& parts, const Proprioception& proprioception,
                                    const StillSceneConfig& config, const cv::Mat& self) {
  const std::vector<ObjectCandidate>& o = parts.scene.objects;
  const int n = static_cast<int>(o.size());
  const Vec3 hands[2] = {proprioception.hand(Arm::kLeft).pose.translation(),
                         proprioception.hand(Arm::kRight).pose.translation()};
  std::vector<PartKind> kind(n);
  std::vector<bool> hand(n);
  for (int i = 0; i < n; ++i) {
    const Vec3& c = o[i].centroid_robot;
    hand[i] = (c - hands[0]).norm() < config.hand_exclusion_m || (c - hands[1]).norm() < config.hand_exclusion_m;
    const bool in_self = !self.empty() && 2 * cv::countNonZero(o[i].mask(o[i].box) & self(o[i].box)) > o[i].area_px;
    const bool inside = c.x() >= config.x_min && c.x() <= config.x_max && c.y() >= config.y_min && c.y() <= config.y_max;
    const bool body = c.z() > config.body_min_z_m;
    kind[i] = hand[i] || in_self || body ? PartKind::kRobot : inside ? PartKind::kInside : PartKind::kOutside;
  }
  for (int i = 0; i < n; ++i)
    if (kind[i] == PartKind::kOutside)
      for (int j = 0; j < n; ++j)
        if (hand[j] && parts.Touch(j, i)) {
          kind[i] = PartKind::kRobot;
          break;
        }
  return kind;
}

}  // namespace

cv::Mat ObserveSelf(const RgbdFrame& frame, const Proprioception& proprioception, const StillSceneConfig& config) {
  const Parts parts = SegmentParts(frame, config);
  const std::vector<PartKind> kind = ClassifyParts(parts, proprioception, config, cv::Mat());
  cv::Mat self(frame.bgr.size(), CV_8UC1, cv::Scalar(0));
  for (size_t i = 0; i < kind.size(); ++i)
    if (kind[i] != PartKind::kRobot) self |= parts.scene.objects[i].mask;
  const int r = std::max(config.merge_gap_px, 1);
  cv::dilate(self, self, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
  return self;
}

StillScene ObservePushScene(const RgbdFrame& frame, const Proprioception& proprioception,
                            const StillSceneConfig& config, const cv::Mat& self) {
  Parts segmented = SegmentParts(frame, config);
  const std::vector<PartKind> kind = ClassifyParts(segmented, proprioception, config, self);
  StillScene& scene = segmented.scene;
  std::vector<ObjectCandidate>& parts = scene.objects;
  const int n = static_cast<int>(parts.size());
  std::vector<int> parent(n);
  for (int i = 0; i < n; ++i) parent[i] = i;
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  if (config.merge_gap_px > 0)
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (kind[i] != PartKind::kRobot && kind[j] != PartKind::kRobot && segmented.Touch(i, j))
          parent[find(j)] = find(i);
  std::vector<bool> cut(n, false);  // by root: the object has a part outside the box
  for (int i = 0; i < n; ++i)
    if (kind[i] == PartKind::kOutside) cut[find(i)] = true;
  std::vector<ObjectCandidate> merged;
  std::vector<int> slot(n, -1);
  for (int i = 0; i < n; ++i) {
    if (kind[i] == PartKind::kRobot) continue;
    const int r = find(i);
    if (cut[r]) continue;
    if (slot[r] < 0) {
      slot[r] = static_cast<int>(merged.size());
      merged.push_back(parts[i]);
      merged.back().mask = parts[i].mask.clone();
      continue;
    }
    ObjectCandidate& m = merged[slot[r]];
    m.mask |= parts[i].mask;
    m.box |= parts[i].box;
    m.area_px += parts[i].area_px;
    m.height_m = std::max(m.height_m, parts[i].height_m);
    m.touches_border = m.touches_border || parts[i].touches_border;
    m.centroid_robot = Vec3::Constant(std::nan(""));  // recomputed below
  }
  std::vector<ObjectCandidate> out;
  for (ObjectCandidate& m : merged) {
    if (std::isnan(m.centroid_robot.x())) {
      // the merged mask's visible-surface centroid
      Vec3 sum = Vec3::Zero();
      long count = 0;
      const CameraIntrinsics& k = frame.camera.intrinsics;
      for (int r = m.box.y; r < m.box.y + m.box.height; ++r) {
        const uint8_t* mk = m.mask.ptr<uint8_t>(r);
        const float* z = frame.depth.ptr<float>(r);
        for (int c = m.box.x; c < m.box.x + m.box.width; ++c)
          if (mk[c] && z[c] > 0) {
            sum += k.BackProject(c, r, z[c]);
            ++count;
          }
      }
      if (count == 0) continue;
      m.centroid_robot = frame.camera.T_robot_camera * (sum / static_cast<double>(count));
    }
    if (m.area_px >= config.min_area_px) out.push_back(std::move(m));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.area_px > b.area_px; });
  scene.objects = std::move(out);
  return std::move(scene);
}

namespace {

// What the robot perceived of the object at one still moment.
struct Look {
  RgbdFrame frame;
  StillScene scene;
  std::optional<TrueObjectLook> truth;  // validation only
};

json CandidateJson(const ObjectCandidate& o) {
  return {{"centroid", VecJson(o.centroid_robot)}, {"area_px", o.area_px}, {"height_m", o.height_m},
          {"touches_border", o.touches_border}};
}

// Validation only: how much of the object's true pixels perception's mask holds (recall) and
// how much of the mask is the object (precision).
void AddMaskScore(const ObjectCandidate& o, const std::optional<TrueObjectLook>& truth, json* rec) {
  if (!truth || truth->mask.empty()) return;
  const int both = cv::countNonZero(o.mask & truth->mask);
  const int in_truth = cv::countNonZero(truth->mask), in_mask = cv::countNonZero(o.mask);
  (*rec)["true_area_px"] = in_truth;
  (*rec)["true_mask_recall"] = in_truth > 0 ? double(both) / in_truth : 0.0;
  (*rec)["true_mask_precision"] = in_mask > 0 ? double(both) / in_mask : 0.0;
}

json ViewJson(const appearance::LearnOutcome& l) {
  return {{"learned", l.learned}, {"view", l.view}, {"new_view", l.new_view}, {"likelihood", l.likelihood}};
}

struct ObjectState {
  int next_trial = 1;
  json trials = json::array();
  std::string caregiver_rng;
  double wall_s = 0, cpu_s = 0;
};

double CpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

json ObjectFileJson(const PushExperimentConfig& config, const std::string& id, const std::string& name,
                    const ObjectState& s, bool finished) {
  json c = ToJson(config);
  c.erase("objects");
  return {{"object", id}, {"name", name}, {"config", c}, {"trials", s.trials}, {"done", s.next_trial - 1},
          {"finished", finished}, {"wall_s", s.wall_s}, {"cpu_s", s.cpu_s}};
}

}  // namespace

json RunPushObject(const PushExperimentConfig& config, const std::string& id, const fs::path& dir,
                   const TruthProbe& truth, bool resume,
                   const std::function<void(int done)>& on_trial, bool save_frames) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = CpuSeconds();
  config.Validate();
  const sim::ObjectCatalogue catalogue = sim::LoadDefaultCatalogue();
  const std::string name = catalogue.Get(id).name;
  EnsureDirectory(dir);
  RunFiles files(dir);
  if (!resume && files.HasState())
    Fail("run folder ", dir.string(), " holds a run already: resume it, or give another folder");

  // the world holds this object alone, on the caregiver's shelf
  sim::SceneSpec scene;
  scene.seed = config.seed;
  scene.objects.push_back({id, std::nullopt, 0.0, ""});
  auto world = sim::World::Create(scene, catalogue);
  // the robot's image of itself at rest: a look at the table before any object is put on it (a
  // world of its own, so that the study's frames and physics stay as they are, resumed or not)
  cv::Mat self;
  {
    sim::SceneSpec empty;
    empty.seed = config.seed;
    auto bare = sim::World::Create(empty, catalogue);
    body::MujocoBody body(*bare, config.body);
    self = ObserveSelf(bare->Render(sim::kOverheadCamera), body.Sense(), config.still);
  }
  appearance::AppearanceModel model(config.appearance);
  ObjectState state;
  Rng caregiver_rng = Rng::Stream(config.seed, "push/caregiver/" + id);
  std::string caregiver_state;
  json config_json = ToJson(config);
  config_json.erase("objects");

  if (resume && files.HasState()) {
    const RunFiles::State saved = files.LoadState();
    const json& loop = saved.loop;
    if (loop.at("config") != config_json)
      Fail(dir.string(), ": the saved run has another configuration than this one (first difference: ",
           FirstDifference(loop.at("config"), config_json),
           "); give the same options, or start it anew in another folder (a run made by another version "
           "of macsi may lack a key this one has)");
    world->RestoreState(saved.world);
    model = appearance::AppearanceModel::Deserialize(saved.appearance, (dir / "state").string());
    caregiver_state = saved.caregiver;
    state.next_trial = loop.at("next_trial").get<int>();
    state.trials = loop.at("trials");
    state.wall_s = loop.at("wall_s").get<double>();
    state.cpu_s = loop.at("cpu_s").get<double>();
    caregiver_rng.SetState(loop.at("caregiver_rng").get<std::string>());
    spdlog::info("resuming {} at trial {} of {}", dir.string(), state.next_trial, config.trials);
  }

  auto elapsed = [&] {
    return std::pair(state.wall_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(),
                     state.cpu_s + CpuSeconds() - cpu_start);
  };
  auto write_trials = [&](bool finished) {
    ObjectState s = state;
    std::tie(s.wall_s, s.cpu_s) = elapsed();
    WriteFileAtomic(dir / "trials.json", ObjectFileJson(config, id, name, s, finished).dump(1) + "\n");
  };

  for (int trial = state.next_trial; trial <= config.trials; ++trial) {
    const auto trial_wall = std::chrono::steady_clock::now();
    // the modules acting in the world are attached afresh at every trial boundary, so that a
    // resumed run continues exactly as an uninterrupted one
    body::MujocoBody body(*world, config.body);
    action::ActionExecutor robot(body, config.action);
    caregiver::Caregiver human(*world, config.caregiver);
    if (!caregiver_state.empty()) human.RestoreState(caregiver_state);
    TimeObserver observer;  // perception runs at the still moments only

    auto look = [&]() {
      Look l;
      l.frame = world->Render(sim::kOverheadCamera);
      const Proprioception p = body.Sense();
      l.scene = ObservePushScene(l.frame, p, config.still, self);
      if (truth) l.truth = truth(*world, l.frame, id);
      return l;
    };

    auto save = [&](const char* moment, const Look& l) {
      if (!save_frames) return;
      char file[64];
      std::snprintf(file, sizeof(file), "trial_%03d_%s.png", trial, moment);
      EnsureDirectory(dir / "frames");
      cv::imwrite((dir / "frames" / file).string(), DrawStillScene(l.frame, l.scene));
    };

    json rec = {{"trial", trial}, {"object", id}};
    // pre: the caregiver puts the object on the table; the robot waits for a still scene and
    // looks for the object, alone
    Look pre;
    json presents = json::array();
    double pre_wait = 0;
    for (int attempt = 0; attempt < config.max_presents; ++attempt) {
      robot.speaker().Say("Please, put the " + name + " on the table", world->time());
      const caregiver::BehaviourOutcome put = human.Present(id, observer, caregiver_rng);
      presents.push_back(caregiver::ToJson(put));
      pre_wait = WaitUntilStill(*world, config);
      pre = look();
      if (pre.scene.single()) break;
    }
    save("pre", pre);
    rec["presents"] = presents;
    rec["side"] = presents.back().value("side", "");
    rec["pre_still_wait_s"] = pre_wait;

    const ObjectCandidate* before = pre.scene.single();
    bool measured = false;
    if (!before) {
      rec["note"] = pre.scene.objects.empty() ? "no object seen at pre" : "several objects seen at pre";
      rec["pre_objects"] = pre.scene.objects.size();
    } else {
      rec["pre"] = CandidateJson(*before);
      AddMaskScore(*before, pre.truth, &rec["pre"]);
      // the main view before: the view the pre image is learned as (the object's most probable
      // view when it reaches the model's new-view likelihood, else a new view)
      const appearance::LearnOutcome pre_view = model.Learn(AppearanceInputOf(pre.frame, *before), id);
      rec["pre"]["view"] = ViewJson(pre_view);
      if (pre.truth && pre.truth->visible_centroid) rec["pre"]["true_centroid"] = VecJson(*pre.truth->visible_centroid);
      if (pre.truth) {  // validation only: the body frame's orientation, row-major
        const Mat3 R = pre.truth->pose.linear();
        rec["pre"]["true_orientation"] = {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)};
      }
      // the long axis the robot sees, to tell end-on pushes from pushes of the long side
      const std::vector<Vec3> surface = SurfacePoints(pre.frame, *before);
      if (const std::optional<TableAxis> axis = TableAxisOf(surface)) {
        rec["pre"]["axis_to_push_deg"] = axis->to_push_deg;
        rec["pre"]["elongation"] = axis->elongation;
      }
      if (pre.truth && pre.truth->axis) {
        rec["pre"]["true_axis_to_push_deg"] = pre.truth->axis->to_push_deg;
        rec["pre"]["true_elongation"] = pre.truth->axis->elongation;
      }

      // the push: the right hand starts beside the object's perceived right edge
      action::ActionRequest req;
      req.type = "push_left";
      req.arm = Arm::kRight;
      req.label = name;
      req.target = before->centroid_robot;
      req.params["stroke"] = config.stroke_m;
      req.params["speed"] = config.speed_m_s;
      req.params["ramp"] = config.ramp_s;
      req.params["gap"] = before->centroid_robot.y() - RightEdgeY(surface, *before) + config.start_clearance_m;
      const action::ActionOutcome outcome = robot.Execute(req, observer);
      rec["push"] = {{"success", outcome.success}, {"contact", outcome.push.contact},
                     {"travel_before_contact_m", outcome.push.travel_before_contact_m},
                     {"travel_after_contact_m", outcome.push.travel_after_contact_m},
                     {"reflex", action::ReflexName(outcome.reflex)}, {"reflex_step", outcome.reflex_step},
                     {"message", outcome.message},
                     {"gap_m", req.params["gap"]}, {"duration_s", outcome.duration_s}};

      // post: the scene comes to rest; the robot looks again
      rec["post_still_wait_s"] = WaitUntilStill(*world, config);
      const Look post = look();
      save("post", post);
      const ObjectCandidate* after = post.scene.single() ? post.scene.single() : post.scene.largest();
      if (post.truth && post.truth->visible_centroid) rec["post_true_centroid"] = VecJson(*post.truth->visible_centroid);
      if (pre.truth && post.truth) {
        const RotationChange r = RotationBetween(pre.truth->pose.linear(), post.truth->pose.linear());
        rec["true_rotation_deg"] = r.angle_deg;
        rec["true_tilt_deg"] = r.tilt_deg;
      }
      if (!after) {
        rec["note"] = "no object seen at post";
      } else {
        if (!post.scene.single()) rec["post_objects"] = post.scene.objects.size();
        rec["post"] = CandidateJson(*after);
        AddMaskScore(*after, post.truth, &rec["post"]);
        // the main view after: the view the post image is learned as, by the same rule as at pre
        // (the object's most probable view when it reaches the new-view likelihood, else the new
        // view the image starts: Fig. 7b of the paper counts a new view as a change). The most
        // probable of the views known before it is learned is kept beside it.
        const appearance::LowLevelFeatures post_input = model.Extract(AppearanceInputOf(post.frame, *after));
        const appearance::Recognition recognised = model.RecognizeLabel(post_input, id);
        const bool known = !recognised.unknown && !recognised.views.empty();
        const uint32_t best_known = known ? recognised.views[0].view : 0;
        const appearance::LearnOutcome post_view = model.Learn(post_input, id);
        const bool by_best_known = config.main_view == "best_known";
        const json learned_json = post_view.learned ? json(post_view.view) : json(nullptr);
        const json best_known_json = known ? json(best_known) : json(nullptr);
        rec["post"]["view"] = ViewJson(post_view);
        rec["post"]["main_view"] = by_best_known ? best_known_json : learned_json;
        rec["post"]["best_known_view"] = best_known_json;
        rec["post"]["best_known_likelihood"] = known ? recognised.views[0].likelihood : 0.0;
        // how well the post image still matches the view of the pre image (0 when that view is
        // not among the ranked ones)
        double pre_view_likelihood = 0;
        for (const appearance::ViewMatch& v : recognised.views)
          if (v.view == pre_view.view) pre_view_likelihood = v.likelihood;
        rec["post"]["pre_view_likelihood"] = pre_view_likelihood;
        if (post.truth && post.truth->visible_centroid) rec["post"]["true_centroid"] = VecJson(*post.truth->visible_centroid);
        const Vec3 d = after->centroid_robot - before->centroid_robot;
        rec["displacement"] = VecJson(d);
        const bool learned_changed = !post_view.learned || post_view.view != pre_view.view;
        const bool best_known_changed = !known || best_known != pre_view.view;
        rec["learned_view_changed"] = learned_changed;
        rec["best_known_view_changed"] = best_known_changed;
        rec["view_changed"] = by_best_known ? best_known_changed : learned_changed;
        if (pre.truth && post.truth && pre.truth->visible_centroid && post.truth->visible_centroid)
          rec["true_displacement"] = VecJson(*post.truth->visible_centroid - *pre.truth->visible_centroid);
        measured = pre_view.learned && post_view.learned;
        if (!measured) rec["note"] = "no appearance features at pre or post";
      }
    }
    rec["measured"] = measured;
    rec["n_views"] = model.ViewsOfLabel(id);
    rec["sim_time_s"] = world->time();
    rec["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - trial_wall).count();
    state.trials.push_back(rec);

    // the trial boundary: save everything a resumed run needs
    caregiver_state = human.SaveState();
    state.next_trial = trial + 1;
    state.caregiver_rng = caregiver_rng.State();
    const auto [wall, cpu] = elapsed();
    const json loop = {{"config", config_json}, {"next_trial", state.next_trial}, {"trials", state.trials},
                       {"caregiver_rng", state.caregiver_rng}, {"wall_s", wall}, {"cpu_s", cpu}};
    const std::string world_state = world->SaveState();
    files.SaveState({world_state, model.Serialize(), json::object(), caregiver_state, loop});
    // continue from the snapshot itself, exactly as a resumed run does
    world->RestoreState(world_state);
    write_trials(trial == config.trials);
    if (on_trial) on_trial(trial);
  }
  write_trials(true);
  return state.trials;
}

// ---- results ----

namespace {

std::vector<PushMeasure> Measures(const json& trials) {
  std::vector<PushMeasure> out;
  for (const json& t : trials) {
    PushMeasure m;
    m.measured = t.value("measured", false);
    if (m.measured) {
      m.displacement = JsonVec(t.at("displacement"));
      m.view_changed = t.at("view_changed").get<bool>();
      if (t.contains("true_displacement")) m.true_displacement = JsonVec(t.at("true_displacement"));
      if (t.contains("true_rotation_deg")) {
        m.true_rotation_deg = t.at("true_rotation_deg").get<double>();
        m.true_tilt_deg = t.at("true_tilt_deg").get<double>();
      }
      // the axis recorded at pre under prefix "" (perceived) or "true_" (validation)
      auto axis = [&](const std::string& prefix) -> std::optional<TableAxis> {
        const json pre = t.value("pre", json::object());
        if (!pre.contains(prefix + "axis_to_push_deg")) return std::nullopt;
        return TableAxis{.to_push_deg = pre[prefix + "axis_to_push_deg"].get<double>(),
                         .elongation = pre[prefix + "elongation"].get<double>()};
      };
      m.axis = axis("");
      m.true_axis = axis("true_");
    }
    out.push_back(m);
  }
  return out;
}

json DirectionJson(const DirectionalRolling& d) {
  auto half = [](const Quartiles& q) {
    return json{{"pushes", q.n}, {"median_dy", q.median}, {"q1_dy", q.q1}, {"q3_dy", q.q3}};
  };
  return {{"along", half(d.along)}, {"across", half(d.across)}, {"round", d.round}, {"toppled", d.toppled},
          {"rolling_class", RollingClassName(d.rolling)}, {"rolls_when_pushed", d.rolls_when_pushed}};
}

}  // namespace

json SummariseObjectTrials(const json& trials, const RollingThresholds& thresholds) {
  const PushSummary s = SummarisePushes(Measures(trials), thresholds);
  json j;
  auto put = [&](const char* axis, const Quartiles& q) {
    j[std::string("median_d") + axis] = q.median;
    j[std::string("q1_d") + axis] = q.q1;
    j[std::string("q3_d") + axis] = q.q3;
  };
  put("x", s.dx);
  put("y", s.dy);
  put("z", s.dz);
  j["view_change_rate"] = s.view_change_rate;
  {
    // both rules of the main view after the push (PushExperimentConfig::main_view), side by side
    int measured = 0, learned = 0, best_known = 0;
    for (const json& t : trials) {
      if (!t.value("measured", false) || !t.contains("learned_view_changed")) continue;
      ++measured;
      learned += t["learned_view_changed"].get<bool>();
      best_known += t["best_known_view_changed"].get<bool>();
    }
    j["view_change_rate_by_rule"] = {{"learned", measured ? static_cast<double>(learned) / measured : 0.0},
                                     {"best_known", measured ? static_cast<double>(best_known) / measured : 0.0}};
  }
  j["topple_rate"] = s.topple_rate;
  j["n_views"] = trials.empty() ? 0 : trials.back().value("n_views", 0);
  j["rolling_class"] = RollingClassName(s.rolling);
  j["trials"] = s.trials;
  j["measured"] = s.measured;
  int lost = 0, unseen = 0, pushes = 0, reflexes = 0;
  std::vector<double> recall, precision;  // perception's masks against the true pixels (validation)
  for (const json& t : trials) {
    const std::string note = t.value("note", "");
    lost += note == "no object seen at post";
    unseen += note.rfind("no object seen at pre", 0) == 0 || note.rfind("several objects seen at pre", 0) == 0;
    if (t.contains("push")) {
      ++pushes;
      reflexes += t["push"].value("reflex", "") == "contact";
    }
    for (const char* moment : {"pre", "post"})
      if (t.contains(moment) && t[moment].contains("true_mask_recall")) {
        recall.push_back(t[moment]["true_mask_recall"].get<double>());
        precision.push_back(t[moment]["true_mask_precision"].get<double>());
      }
  }
  j["lost_at_post"] = lost;       // out of the sensor's view after the push
  j["not_alone_at_pre"] = unseen;  // not seen alone on the table before it (no push)
  // strokes the hand's contact reflex ended early (the force at the hand jumped), of the pushes made
  j["contact_reflex_rate"] = pushes ? static_cast<double>(reflexes) / pushes : 0.0;
  j["perceived_vs_true_error_m"] = {{"x", s.perceived_vs_true_error.x()},
                                    {"y", s.perceived_vs_true_error.y()},
                                    {"z", s.perceived_vs_true_error.z()},
                                    {"n", s.validated}};
  // perception's masks at pre and post against the object's true pixels (validation only)
  const Quartiles mask_recall = QuartilesOf(recall), mask_precision = QuartilesOf(precision);
  j["true_mask"] = {{"recall_median", mask_recall.median}, {"recall_q1", mask_recall.q1},
                    {"precision_median", mask_precision.median}, {"looks", recall.size()}};
  // what the object truly did, to read the view changes against (validation only)
  j["true_rotation"] = {{"median_deg", s.true_rotation_median_deg}, {"turn_rate", s.true_turn_rate},
                        {"tilt_rate", s.true_tilt_rate},
                        {"unexplained_view_change_rate", s.unexplained_view_change_rate}};
  // the pushes that hit it end-on against those that hit its long side (perceived axis)
  j["by_direction"] = DirectionJson(s.by_direction);
  j["perceived_vs_true_axis_deg"] = {{"median", s.axis_error_deg}, {"n", s.axis_validated}};
  // per resting side the caregiver chose (how the rolling depends on it)
  std::map<std::string, json> by_side;
  for (const json& t : trials) by_side[t.value("side", "")].push_back(t);
  json sides = json::object();
  // the class read by push direction: the most mobile over all pushes and over each resting side
  // alone (a can "rolls along an axis when it lies on its side"); RollingClass runs from the most
  // mobile class to the least
  RollingClass by_direction = s.by_direction.rolling;
  std::string when = s.by_direction.rolls_when_pushed, on_side;
  for (const auto& [side, ts] : by_side) {
    const PushSummary ss = SummarisePushes(Measures(ts), thresholds);
    if (ss.by_direction.rolling < by_direction) {
      by_direction = ss.by_direction.rolling;
      when = ss.by_direction.rolls_when_pushed;
      on_side = side;
    }
    sides[side.empty() ? "unknown" : side] = {{"trials", ss.trials}, {"measured", ss.measured},
                                              {"median_dy", ss.dy.median}, {"view_change_rate", ss.view_change_rate},
                                              {"rolling_class", RollingClassName(ss.rolling)},
                                              {"by_direction", DirectionJson(ss.by_direction)}};
  }
  j["by_side"] = sides;
  j["rolling_class_by_direction"] = RollingClassName(by_direction);
  j["rolls_when_pushed"] = when;  // "along" (end-on), "across" (long side) or empty
  j["rolls_on_side"] = on_side;   // the resting side it rolls on, empty when over all its pushes
  return j;
}

namespace {

// The paper's figures for the report (Ivaldi et al. 2014, §III-A, Fig. 9 and 13).
struct PaperFigure {
  const char* rolling;
  const char* view_change;
};
const std::map<std::string, PaperFigure>& PaperFigures() {
  static const std::map<std::string, PaperFigure> f = {
      {"gray_dog", {"does not roll", "20–30 %"}},
      {"green_box", {"does not roll", "–"}},
      {"blue_soda_can", {"rolls along an axis", "–"}},
      {"blue_ball", {"rolls freely", "–"}},
      {"red_bear", {"does not roll", "< 5 %"}},
      {"blue_octopus", {"does not roll", "–"}},
      {"white_bottle", {"rolls along an axis", "20–30 %"}},
      {"violet_sphere", {"rolls freely", "–"}},
      {"chicken", {"does not roll", "> 60 %"}},
      {"red_soda_can", {"rolls along an axis", "–"}},
      {"yellow_train", {"rolls along an axis", "> 60 %"}},
      {"cow", {"does not roll", "–"}},
      {"yellow_car", {"rolls along an axis", "–"}},
      {"cubes", {"does not roll", "> 60 %"}},
  };
  return f;
}

std::string ClassText(const std::string& c) {
  if (c == "rolls_freely") return "rolls freely";
  if (c == "rolls_along_axis") return "rolls along an axis";
  return "does not roll";
}

std::string Fixed(double v, int prec) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}

// "rolls along an axis (on wheels, pushed end-on)" and the like, from an object's summary.
std::string DirectionText(const json& s) {
  std::string t = ClassText(s["rolling_class_by_direction"].get<std::string>());
  const std::string when = s["rolls_when_pushed"].get<std::string>(), side = s["rolls_on_side"].get<std::string>();
  std::vector<std::string> how;
  if (!side.empty()) {
    how.push_back(side);
    std::replace(how.back().begin(), how.back().end(), '_', ' ');
  }
  if (when == "along") how.push_back("pushed end-on");
  if (when == "across") how.push_back("pushed on its long side");
  for (size_t i = 0; i < how.size(); ++i) t += (i == 0 ? " (" : ", ") + how[i];
  return how.empty() ? t : t + ")";
}

}  // namespace

json WritePushResults(const PushExperimentConfig& config, const fs::path& dir, double wall_s) {
  const sim::ObjectCatalogue catalogue = sim::LoadDefaultCatalogue();
  const std::vector<std::string> ids =
      config.objects.empty() ? sim::ObjectCatalogue::LoadToys(sim::DefaultAssetDir()).ids() : config.objects;
  json objects = json::object();
  json all_trials = json::array();
  double object_wall = 0, object_cpu = 0;
  int pushes = 0;
  for (const std::string& id : ids) {
    const fs::path f = dir / "objects" / id / "trials.json";
    if (!fs::exists(f)) continue;
    const json o = json::parse(ReadFile(f));
    json s = SummariseObjectTrials(o.at("trials"), config.rolling);
    s["name"] = catalogue.Get(id).name;
    s["finished"] = o.value("finished", false);
    objects[id] = s;
    object_wall += o.value("wall_s", 0.0);
    object_cpu += o.value("cpu_s", 0.0);
    pushes += static_cast<int>(o.at("trials").size());
    for (const json& t : o.at("trials")) all_trials.push_back(t);
  }
  // the study's own checks (MISSION.md §3, issue 8)
  std::vector<double> ex, ey;
  for (const json& t : all_trials)
    if (t.value("measured", false) && t.contains("true_displacement")) {
      const Vec3 e = (JsonVec(t["displacement"]) - JsonVec(t["true_displacement"])).cwiseAbs();
      ex.push_back(e.x());
      ey.push_back(e.y());
    }
  json result;
  result["config"] = ToJson(config);
  result["config"]["objects"] = ids;
  result["objects"] = objects;
  result["order"] = ids;  // the objects in catalogue (the paper's Fig. 8) order
  result["pushes"] = pushes;
  result["wall_s"] = wall_s;
  result["worker_wall_s"] = object_wall;
  result["worker_cpu_s"] = object_cpu;
  result["perceived_vs_true_error_m"] = {{"x", QuartilesOf(ex).median}, {"y", QuartilesOf(ey).median}, {"n", ex.size()}};
  WriteFileAtomic(dir / "result.json", result.dump(1) + "\n");

  // objects.csv: one row per object
  std::ostringstream oc;
  oc << "object,name,trials,measured,median_dx,q1_dx,q3_dx,median_dy,q1_dy,q3_dy,median_dz,q1_dz,q3_dz,"
        "view_change_rate,topple_rate,n_views,rolling_class,err_x_m,err_y_m,err_z_m,pushes_along,median_dy_along,"
        "pushes_across,median_dy_across,rolling_class_by_direction,rolls_when_pushed,rolls_on_side\n";
  for (const std::string& id : ids) {
    if (!objects.contains(id)) continue;
    const json& s = objects[id];
    oc << id << ",\"" << s["name"].get<std::string>() << "\"," << s["trials"] << "," << s["measured"];
    for (const char* a : {"x", "y", "z"})
      for (const char* k : {"median_d", "q1_d", "q3_d"}) oc << "," << s[std::string(k) + a].get<double>();
    oc << "," << s["view_change_rate"].get<double>() << "," << s["topple_rate"].get<double>() << "," << s["n_views"]
       << "," << s["rolling_class"].get<std::string>();
    for (const char* a : {"x", "y", "z"}) oc << "," << s["perceived_vs_true_error_m"][a].get<double>();
    const json& d = s["by_direction"];
    oc << "," << d["along"]["pushes"] << "," << d["along"]["median_dy"].get<double>() << "," << d["across"]["pushes"]
       << "," << d["across"]["median_dy"].get<double>() << "," << s["rolling_class_by_direction"].get<std::string>()
       << "," << s["rolls_when_pushed"].get<std::string>() << "," << s["rolls_on_side"].get<std::string>();
    oc << "\n";
  }
  WriteFileAtomic(dir / "objects.csv", oc.str());

  // trials.csv: one row per push, the perceived measurements and, for validation, the true ones
  std::ostringstream tc;
  tc << "object,trial,side,measured,pre_x,pre_y,pre_z,post_x,post_y,post_z,dx,dy,dz,pre_view,post_view,"
        "post_best_known_view,post_best_known_likelihood,post_pre_view_likelihood,view_changed,best_known_view_changed,"
        "new_view,n_views,push_contact,"
        "push_reflex,true_dx,true_dy,true_dz,true_rotation_deg,true_tilt_deg,axis_to_push_deg,elongation,note\n";
  for (const json& t : all_trials) {
    auto v3 = [&](const json& p, const char* key) {
      std::string s;
      for (int i = 0; i < 3; ++i) s += "," + (p.contains(key) ? std::to_string(p[key][i].get<double>()) : "");
      return s;
    };
    auto num_of = [](const json& j, const char* key) {
      return j.contains(key) ? std::to_string(j[key].get<double>()) : std::string();
    };
    auto num = [&](const char* key) { return num_of(t, key); };
    auto flag = [&](const char* key) { return t.contains(key) ? (t[key].get<bool>() ? "1" : "0") : ""; };
    const json pre = t.value("pre", json::object()), post = t.value("post", json::object());
    tc << t["object"].get<std::string>() << "," << t["trial"] << "," << t.value("side", "") << ","
       << (t.value("measured", false) ? 1 : 0) << v3(pre, "centroid") << v3(post, "centroid") << v3(t, "displacement")
       << "," << (pre.contains("view") ? std::to_string(pre["view"]["view"].get<int>()) : "") << ","
       << (post.contains("view") ? std::to_string(post["view"]["view"].get<int>()) : "") << ","
       << (post.contains("best_known_view") && !post["best_known_view"].is_null()
               ? std::to_string(post["best_known_view"].get<int>())
               : "")
       << "," << num_of(post, "best_known_likelihood") << "," << num_of(post, "pre_view_likelihood") << ","
       << flag("view_changed") << "," << flag("best_known_view_changed") << ","
       << (post.contains("view") ? (post["view"]["new_view"].get<bool>() ? "1" : "0") : "") << "," << t["n_views"]
       << "," << (t.contains("push") ? (t["push"]["contact"].get<bool>() ? "1" : "0") : "") << ","
       << (t.contains("push") ? t["push"]["reflex"].get<std::string>() : "") << v3(t, "true_displacement") << ","
       << num("true_rotation_deg") << "," << num("true_tilt_deg") << "," << num_of(pre, "axis_to_push_deg") << ","
       << num_of(pre, "elongation") << ",\""
       << t.value("note", "") << "\"\n";
  }
  WriteFileAtomic(dir / "trials.csv", tc.str());

  // report.md
  std::ostringstream md;
  md << "# Experiment III-A: the push-left study\n\n";
  md << pushes << " pushes of " << objects.size() << " objects (" << config.trials << " each, seed " << config.seed
     << "), right hand, push_left at a fixed stroke: the hand travels " << config.stroke_m
     << " m along +y beyond first contact at " << config.speed_m_s << " m/s. Displacements are those of the "
     << "perceived visible-surface centroid between the still scenes before and after the push, robot frame "
        "(x forward, y left, z up; the paper's iCub frame has x backward and y right).\n\n";
  md << "| object | median Δx (m) | median Δy [q1, q3] (m) | median Δz (m) | main view changed | views | class "
        "| class by push direction | paper: class | paper: view change | error vs truth x / y (mm) |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string& id : ids) {
    if (!objects.contains(id)) continue;
    const json& s = objects[id];
    const auto it = PaperFigures().find(id);
    md << "| " << s["name"].get<std::string>() << " | " << Fixed(s["median_dx"].get<double>(), 3) << " | "
       << Fixed(s["median_dy"].get<double>(), 3) << " [" << Fixed(s["q1_dy"].get<double>(), 3) << ", "
       << Fixed(s["q3_dy"].get<double>(), 3) << "] | " << Fixed(s["median_dz"].get<double>(), 3) << " | "
       << Fixed(100 * s["view_change_rate"].get<double>(), 0) << " % | " << s["n_views"] << " | "
       << ClassText(s["rolling_class"].get<std::string>()) << " | " << DirectionText(s) << " | "
       << (it != PaperFigures().end() ? it->second.rolling : "–") << " | "
       << (it != PaperFigures().end() ? it->second.view_change : "–") << " | "
       << Fixed(1000 * s["perceived_vs_true_error_m"]["x"].get<double>(), 1) << " / "
       << Fixed(1000 * s["perceived_vs_true_error_m"]["y"].get<double>(), 1) << " |\n";
  }
  md << "\nThe main view before a push is the view its pre image is learned as (the object's most probable "
        "view when its likelihood reaches the new-view likelihood, "
     << config.appearance.recognition.new_view_likelihood
     << ", else a new view); after the push, "
     << (config.main_view == "best_known"
             ? "the most probable of the object's views known before the post image is learned (`main_view: "
               "best_known`)"
             : "the view the post image is learned as, by the same rule (a post image that starts a new view "
               "changed it, as in the paper's Fig. 7b)")
     << ". Each object has its own appearance model; views counts its views at the end.";
  {
    const appearance::CropConfig& crop = config.appearance.crop;
    if (crop.learn_phase_shifts > 0 || crop.learn_turns_deg > 0) {
      md << " A learned view also holds the crop sampled otherwise (`crop.learn_phase_shifts` "
         << crop.learn_phase_shifts << ": half a pixel off";
      if (crop.learn_turns_deg > 0)
        md << "; turned by ±" << Fixed(crop.learn_turns_deg, 0) << "° up to ±"
           << Fixed(crop.learn_turns_deg * crop.learn_turn_steps, 0) << "°";
      md << "), so that the object slid or turned a little still matches it.";
    }
  }
  md << "\n";
  md << "\nPaper (§III-A, Fig. 9, 13): z displacement negligible; the red bear's main view changes in < 5 % of "
        "pushes, the train's, chicken's and cubes' in > 60 %, the gray dog's and the bottle's in 20–30 %; median "
        "y displacement > 0.3 m: spherical (rolls), 0.15–0.3 m: cylinder or wheels (rolls along an axis), "
        "otherwise does not roll. The paper gives the classes as a figure; the \"paper: class\" column is the "
        "class its discussion assigns to each shape.\n\n";
  md << "The class by push direction reads the same thresholds on the pushes that did not topple the object "
        "(|Δz| ≤ "
     << kToppleDz
     << " m), split by the long axis the robot perceives before each push (the principal direction of the "
        "visible surface on the table, for footprints elongated by more than "
     << kElongated << "): pushed end-on (within " << kAlongAxisDeg
     << "° of the axis) or on its long side. An object rolls along an axis when one of the two directions has a "
        "median above "
     << config.rolling.axis_m << " m and the other does not (each with at least " << kMinPushesPerDirection
     << " pushes), over all its pushes or on one resting side. With the caregiver's random yaw a toy car on its "
        "wheels rolls only when pushed within about 35° of its length (about 40 % of the yaws), a lying can only "
        "when pushed more than about 30° off its axis, so the median over all pushes hides the axis.\n\n";
  md << "Median y displacement per resting side the caregiver chose:\n\n";
  for (const std::string& id : ids) {
    if (!objects.contains(id)) continue;
    const json& s = objects[id];
    md << "- " << s["name"].get<std::string>() << ":";
    for (const auto& [side, b] : s["by_side"].items())
      md << " " << side << " " << Fixed(b["median_dy"].get<double>(), 3) << " m (" << b["measured"] << " pushes, "
         << ClassText(b["rolling_class"].get<std::string>()) << ", view change "
         << Fixed(100 * b["view_change_rate"].get<double>(), 0) << " %);";
    md << "\n";
  }
  md << "\nPushes not measured (the object out of the sensor's view after the push):";
  for (const std::string& id : ids)
    if (objects.contains(id) && objects[id]["lost_at_post"].get<int>() > 0)
      md << " " << objects[id]["name"].get<std::string>() << " " << objects[id]["lost_at_post"] << ";";
  md << "\n\nStrokes the hand's contact reflex ended early (the external force at the hand jumped):";
  for (const std::string& id : ids)
    if (objects.contains(id) && objects[id].value("contact_reflex_rate", 0.0) > 0)
      md << " " << objects[id]["name"].get<std::string>() << " "
         << Fixed(100 * objects[id]["contact_reflex_rate"].get<double>(), 0) << " %;";
  md << "\n\nToppling or standing up (|Δz| > " << kToppleDz << " m):";
  for (const std::string& id : ids)
    if (objects.contains(id) && objects[id]["topple_rate"].get<double>() > 0)
      md << " " << objects[id]["name"].get<std::string>() << " "
         << Fixed(100 * objects[id]["topple_rate"].get<double>(), 0) << " %;";
  md << "\n\nPerceived vs true displacement (the true visible-surface centroid from the segmentation render, "
        "for validation only): median absolute error "
     << Fixed(1000 * result["perceived_vs_true_error_m"]["x"].get<double>(), 1) << " mm in x, "
     << Fixed(1000 * result["perceived_vs_true_error_m"]["y"].get<double>(), 1) << " mm in y over " << ex.size()
     << " pushes.";
  md << " Perception's object masks against the true pixels (pre and post looks), median recall "
        "(lower quartile) / precision:";
  for (const std::string& id : ids)
    if (objects.contains(id) && objects[id].contains("true_mask") && objects[id]["true_mask"]["looks"].get<int>() > 0)
      md << " " << objects[id]["name"].get<std::string>() << " "
         << Fixed(100 * objects[id]["true_mask"]["recall_median"].get<double>(), 1) << " ("
         << Fixed(100 * objects[id]["true_mask"]["recall_q1"].get<double>(), 1) << ") / "
         << Fixed(100 * objects[id]["true_mask"]["precision_median"].get<double>(), 1) << " %;";
  md << " Perceived vs true long axis (the same principal direction of the true visible surface), median "
        "absolute difference of its angle to the push:";
  for (const std::string& id : ids)
    if (objects.contains(id) && objects[id]["perceived_vs_true_axis_deg"]["n"].get<int>() > 0)
      md << " " << objects[id]["name"].get<std::string>() << " "
         << Fixed(objects[id]["perceived_vs_true_axis_deg"]["median"].get<double>(), 1) << "°;";
  md << "\n\n";
  md << "What the pushes truly did to each object, to read the view changes against (the object's true "
        "orientation before and after, for validation only): the share of pushes that turned it by more than "
     << kTurnDeg << "°, the share that tilted it by more than " << kTiltDeg
     << "° (its up direction seen from the object moved that much: it tipped onto another side, or rolled), and "
        "the share whose main view changed, and the share whose main view changed although the object neither turned "
        "nor tilted that much (the appearance model's own noise):";
  for (const std::string& id : ids) {
    if (!objects.contains(id) || !objects[id].contains("true_rotation")) continue;
    const json& r = objects[id]["true_rotation"];
    md << " " << objects[id]["name"].get<std::string>() << " " << Fixed(100 * r["turn_rate"].get<double>(), 0)
       << " / " << Fixed(100 * r["tilt_rate"].get<double>(), 0) << " / "
       << Fixed(100 * objects[id]["view_change_rate"].get<double>(), 0) << " / "
       << Fixed(100 * r.value("unexplained_view_change_rate", 0.0), 0) << " %;";
  }
  md << "\n\nWall time " << Fixed(wall_s, 0) << " s (worker processes: " << Fixed(object_wall, 0) << " s wall, "
     << Fixed(object_cpu, 0) << " s CPU in all); the paper's 420 pushes took 6–7 hours on the robot.\n\n";
  md << "![Fig. 9a](fig9a_displacement.png)\n\n![Fig. 9b](fig9b_views.png)\n\n![Fig. 13](fig13_rolling.png)\n\n";
  md << "Files: `result.json` (per object: quartiles of Δx, Δy, Δz, view_change_rate, n_views, rolling_class, "
        "perceived_vs_true_error_m, by_side, by_direction, rolling_class_by_direction; config; wall time), `objects.csv` (one row per object), "
        "`trials.csv` (one row per push, with the perceived axis and, for validation, the true displacement and "
        "rotation), `objects/<id>/trials.json` "
        "(everything each push recorded).\n";
  WriteFileAtomic(dir / "report.md", md.str());
  return result;
}

// ---- the study ----

void RunPushWorker(const PushExperimentConfig& config, const std::string& id, const fs::path& out,
                   const TruthProbe& truth, bool save_frames) {
  const fs::path study_file = out / "study.json";
  if (!fs::exists(study_file)) Fail("push worker: ", study_file.string(), " is missing (start the study without --worker)");
  json mine = ToJson(config), theirs = json::parse(ReadFile(study_file)).at("config");
  mine.erase("objects");
  theirs.erase("objects");
  if (mine != theirs)
    Fail("push worker: the configuration differs from the study's (", study_file.string(),
         "; first difference: ", FirstDifference(theirs, mine), ")");
  RunPushObject(config, id, out / "objects" / id, truth, true, {}, save_frames);
}

json RunPushExperiment(const PushExperimentConfig& config_in, const PushRunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  PushExperimentConfig config = config_in;
  const sim::ObjectCatalogue catalogue = sim::LoadDefaultCatalogue();
  if (config.objects.empty()) config.objects = sim::ObjectCatalogue::LoadToys(sim::DefaultAssetDir()).ids();
  for (const auto& id : config.objects) catalogue.Get(id);  // unknown ids fail here
  config.Validate();
  const fs::path out = options.out;
  EnsureDirectory(out);

  // the study file: the resolved config and the wall time of earlier invocations
  const fs::path study_file = out / "study.json";
  double wall_before = 0;
  if (fs::exists(study_file)) {
    if (!options.resume)
      Fail("run folder ", out.string(), " holds a study already: give --resume to continue it, or another --out");
    const json s = json::parse(ReadFile(study_file));
    if (s.at("config") != ToJson(config))
      Fail(out.string(), ": the study there has another configuration (", study_file.string(),
           "; first difference: ", FirstDifference(s.at("config"), ToJson(config)),
           "); give the same options to resume it, or start it anew in another folder (a study made by another "
           "version of macsi may lack a key this one has)");
    wall_before = s.value("wall_s", 0.0);
  }
  auto wall_now = [&] {
    return wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  auto save_study = [&] {
    WriteFileAtomic(study_file, json{{"config", ToJson(config)}, {"wall_s", wall_now()}}.dump(1) + "\n");
  };
  save_study();

  auto object_dir = [&](const std::string& id) { return out / "objects" / id; };
  auto done_of = [&](const std::string& id) {
    const fs::path f = object_dir(id) / "trials.json";
    if (!fs::exists(f)) return 0;
    try {
      return json::parse(ReadFile(f)).value("done", 0);
    } catch (const std::exception&) {
      return 0;
    }
  };
  std::vector<std::string> todo;
  for (const auto& id : config.objects)
    if (done_of(id) < config.trials) todo.push_back(id);
  const int total = config.trials * static_cast<int>(config.objects.size());
  auto done_all = [&] {
    int d = 0;
    for (const auto& id : config.objects) d += std::min(done_of(id), config.trials);
    return d;
  };

  Progress progress("pushes", total, options.progress);
  progress.Update(done_all());
  int jobs = options.jobs;
  if (jobs <= 0) jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (jobs == 1 || todo.size() <= 1) {
    for (const auto& id : todo) {
      const int others = done_all() - done_of(id);
      RunPushObject(config, id, object_dir(id), options.truth, true, [&](int done) {
        progress.Update(others + done, id);
        save_study();
      }, options.save_frames);
    }
  } else {
    // one worker process per object, `jobs` at a time; this process watches their trial files
    std::vector<ProcessRun> runs;
    for (const auto& id : todo) {
      ProcessRun r;
      r.name = id;
      r.args = {"experiment", "push", "--worker", "--objects", id, "--out", out.string(), "--resume", "--quiet"};
      r.args.insert(r.args.end(), options.worker_args.begin(), options.worker_args.end());
      if (options.save_frames) r.args.push_back("--save-frames");
      r.log_file = out / "logs" / (id + ".log");
      runs.push_back(r);
    }
    std::vector<ProcessResult> results;
    std::atomic<bool> finished{false};
    std::thread runner([&] {
      results = RunProcesses(runs, jobs);
      finished = true;
    });
    while (!finished) {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      progress.Update(done_all());
      save_study();
    }
    runner.join();
    int failed = 0;
    for (const auto& r : results) failed += r.exit_code != 0;
    if (failed) {
      save_study();
      WritePushResults(config, out, wall_now());
      Fail("push experiment: ", failed, " of ", results.size(), " object runs failed (logs in ",
           (out / "logs").string(), "); --resume continues them");
    }
  }
  progress.Finish();
  save_study();
  const json result = WritePushResults(config, out, wall_now());
  if (options.plots)
    RunPlotScript("push_plots.py", {(out / "result.json").string(), out.string()});
  return result;
}

}  // namespace macsi::experiments
