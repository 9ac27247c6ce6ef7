#include "macsi/caregiver/evaluation_database.h"

#include <cstdio>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/common/random.h"
#include "macsi/common/rgbd_frame.h"
#include "macsi/sim/world.h"

namespace macsi::caregiver {

namespace fs = std::filesystem;

namespace {

std::string ImageName(int i) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%03d", i);
  return buf;
}

// The order of the objects: rounds over every object, shuffled within each round, never the
// same object twice in a row.
std::vector<std::string> Schedule(const std::vector<std::string>& objects, int images, Rng& rng) {
  std::vector<std::string> order;
  while (static_cast<int>(order.size()) < images) {
    std::vector<std::string> round = objects;
    Shuffle(round, rng);
    if (!order.empty() && round.size() > 1 && round.front() == order.back()) std::swap(round.front(), round.back());
    for (const std::string& id : round)
      if (static_cast<int>(order.size()) < images) order.push_back(id);
  }
  return order;
}

}  // namespace

EvaluationDatabaseSummary RecordEvaluationDatabase(const EvaluationDatabaseConfig& config,
                                                   const sim::ObjectCatalogue& catalogue, const fs::path& dir,
                                                   const EvaluationProgress& progress) {
  if (config.objects.empty()) Fail("evaluation database: no objects");
  if (config.images < static_cast<int>(config.objects.size()))
    Fail("evaluation database: ", config.images, " images cannot show each of the ", config.objects.size(),
         " objects");
  if (config.attempts < 1) Fail("evaluation database: attempts = ", config.attempts, " (expected >= 1)");

  // every object starts on the storage shelf
  sim::SceneSpec scene;
  scene.seed = config.seed;
  scene.camera = config.camera;
  for (const std::string& id : config.objects) {
    catalogue.Get(id);  // a precise error for unknown ids
    sim::ObjectPlacement p;
    p.id = id;
    scene.objects.push_back(p);
  }
  auto world = sim::World::Create(scene, catalogue);
  CaregiverConfig cg = config.caregiver;
  cg.teacher = TeacherProfile::kUnbiased;
  Caregiver caregiver(*world, cg);
  EnsureDirectory(dir);

  Rng schedule_rng = Rng::Stream(config.seed, "evaldb_schedule");
  Rng placement_rng = Rng::Stream(config.seed, "evaldb_placement");
  const std::vector<std::string> order = Schedule(config.objects, config.images, schedule_rng);
  // each object's sides in turn, from a random first side
  std::map<std::string, int> next_side;
  for (const std::string& id : config.objects)
    next_side[id] = schedule_rng.UniformInt(static_cast<int>(catalogue.Get(id).sides.size()));

  EvaluationDatabaseSummary summary;
  TimeObserver no_observer;
  const double t0 = world->time();
  nlohmann::json labels = nlohmann::json::array();
  for (int i = 0; i < config.images; ++i) {
    const std::string& id = order[i];
    const sim::ObjectSpec& spec = catalogue.Get(id);
    PresentRequest request;
    request.side = spec.sides[next_side[id] % spec.sides.size()].name;
    ++next_side[id];
    BehaviourOutcome outcome;
    std::string why;
    for (int attempt = 0; attempt < config.attempts; ++attempt) {
      outcome = caregiver.Present(id, no_observer, placement_rng, request);
      const std::vector<std::string> on_table = caregiver.ObjectsOnTable();
      why.clear();
      if (!outcome.success) why = outcome.message;
      else if (on_table.size() != 1) why = std::to_string(on_table.size()) + " objects on the table";
      else if (!caregiver.HandOutOfView(sim::kOverheadCamera)) why = "the hand is in view";
      if (why.empty()) break;
      spdlog::warn("evaldb: image {} ({}), attempt {}: {}", ImageName(i), id, attempt + 1, why);
    }
    if (!why.empty())
      Fail("evaluation database: the caregiver could not place ", id, " for image ", ImageName(i), " after ",
           config.attempts, " attempts: ", why);

    const RgbdFrame frame = world->Render(sim::kOverheadCamera);
    WriteRgbdFrame(dir / ImageName(i), frame);
    EvaluationImage image{ImageName(i), id, outcome};
    labels.push_back({{"image", image.image}, {"object", id}});
    ++summary.per_object[id];
    summary.images.push_back(image);
    if (progress) progress(i + 1, config.images, image, *world);
  }
  summary.simulated_s = world->time() - t0;

  nlohmann::json info = {
      {"format", "macsi-evaluation-database/1"},
      {"seed", config.seed},
      {"objects", config.objects},
      {"images", config.images},
      {"layout", "NNN/rgb.png, NNN/depth.png (16-bit mm), NNN/depth_vis.png, NNN/camera.json; labels.json"},
      {"camera", {{"width", config.camera.width}, {"height", config.camera.height}, {"noise", config.camera.noise}}},
      {"per_object", summary.per_object},
  };
  WriteFileAtomic(dir / "database.json", info.dump(2) + "\n");
  WriteFileAtomic(dir / "labels.json", nlohmann::json({{"images", labels}}).dump(2) + "\n");
  return summary;
}

std::vector<std::pair<std::string, std::string>> ReadEvaluationLabels(const fs::path& dir) {
  const fs::path path = dir / "labels.json";
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadFile(path));
  } catch (const nlohmann::json::exception& e) {
    Fail(path.string(), ": malformed JSON: ", e.what());
  }
  std::vector<std::pair<std::string, std::string>> out;
  if (!j.contains("images") || !j["images"].is_array()) Fail(path.string(), ": expected {\"images\": [...]}");
  for (const auto& e : j["images"]) {
    if (!e.contains("image") || !e.contains("object") || !e["image"].is_string() || !e["object"].is_string())
      Fail(path.string(), ": each entry needs string keys image and object");
    out.emplace_back(e["image"].get<std::string>(), e["object"].get<std::string>());
  }
  return out;
}

}  // namespace macsi::caregiver
