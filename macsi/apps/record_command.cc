// `macsi record --topics T1,T2 --out DIR [--duration S] [--config FILE]`: records DDS topics of
// any type into a rosbag2-compatible bag (DIR/metadata.yaml + DIR/DIR_0.db3) until SIGINT/SIGTERM
// or the duration. Replay RGB-D with `macsi perceive --source bag:DIR`.
#include <cstdio>
#include <memory>

#include <spdlog/spdlog.h>

#include "macsi/apps/commands.h"
#include "macsi/common/yaml_reader.h"
#include "macsi/middleware/bag.h"
#include "macsi/middleware/process.h"

namespace macsi::apps {

void AddRecordCommand(CLI::App& app) {
  struct Options {
    std::vector<std::string> topics;
    std::string out, config;
    double duration_s = 0;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("record", "Record DDS topics into a rosbag2 (sqlite3) bag");
  cmd->add_option("--topics", o->topics, "ROS topic names, e.g. camera/color/image_raw")->required()->delimiter(',');
  cmd->add_option("--out", o->out, "Bag folder to create")->required();
  cmd->add_option("--duration", o->duration_s, "Stop after this many seconds (0: on SIGINT/SIGTERM)");
  cmd->add_option("--config", o->config, "YAML with a middleware: section");
  cmd->callback([o] {
    middleware::StopSignals stop;
    middleware::ParticipantConfig pc;
    if (!o->config.empty()) {
      YamlReader r(LoadYamlFile(o->config)["middleware"], o->config + ": middleware");
      middleware::ReadParticipantConfig(r, &pc);
    }
    middleware::Participant participant("record", pc);
    middleware::BagWriter writer(o->out);
    auto recorder = std::make_unique<middleware::BagRecorder>(participant, writer, o->topics);
    double elapsed = 0;
    while (!stop.stop_requested() && (o->duration_s <= 0 || elapsed < o->duration_s)) {
      stop.Wait(0.2);
      elapsed += 0.2;
      recorder->Poll();
    }
    if (recorder->Poll() > 0) spdlog::warn("record: some topics never had a publisher");
    recorder.reset();  // no more writes once the subscriptions are gone
    writer.Close();
    std::printf("record: %lld messages in %s\n", static_cast<long long>(writer.message_count()), o->out.c_str());
  });
}

}  // namespace macsi::apps
