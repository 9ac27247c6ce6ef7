// `macsi bench middleware`: 640x480 RGB-D frames (bgr8 + 32FC1 depth + CameraInfo + FrameInfo,
// 2.15 MB) from a sender process to this process over Fast DDS on loopback (shared memory),
// paced at several rates and as fast as possible. Prints JSON: delivered frames, rate, latency
// (send to reassembled RgbdFrame in the receiver) p50/p99.
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "macsi/apps/commands.h"
#include "macsi/middleware/process.h"
#include "macsi/middleware/stream_bench.h"

namespace macsi::apps {

namespace {

struct BenchOptions {
  int frames = 300;
  std::vector<double> rates = {30, 100, 150, 200, 0};
  bool shared_memory = true;
  // the sender side (run by the benchmark itself in a child process)
  bool sender = false;
  double sender_rate = 0;
};

nlohmann::json RunOne(const BenchOptions& o, double rate) {
  namespace mw = macsi::middleware;
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  std::vector<std::string> argv = {self, "bench", "middleware", "--sender", "--sender-rate", std::to_string(rate),
                                   "--frames", std::to_string(o.frames)};
  if (!o.shared_memory) argv.push_back("--udp");
  mw::ParticipantConfig pc;
  pc.transport.shared_memory = o.shared_memory;
  mw::Participant p("bench_receiver", pc);
  mw::ChildProcess sender(argv);
  const mw::StreamReceiveResult r = mw::ReceiveFrames(p, o.frames, 5);
  sender.Wait(30);
  const double span = r.last_s - r.first_s;
  return {{"target_hz", rate == 0 ? nlohmann::json("max") : nlohmann::json(rate)},
          {"frames_sent", o.frames},
          {"frames_received", r.received},
          {"frames_lost", o.frames - r.received},
          {"corrupt", r.corrupt},
          {"received_hz", r.received > 1 && span > 0 ? (r.received - 1) / span : 0.0},
          {"latency_p50_ms", r.Percentile(0.5)},
          {"latency_p99_ms", r.Percentile(0.99)},
          {"latency_max_ms", r.Percentile(1.0)}};
}

}  // namespace

void AddBenchMiddleware(CLI::App& bench) {
  auto o = std::make_shared<BenchOptions>();
  auto* cmd = bench.add_subcommand("middleware", "640x480 RGB-D frames between two processes over Fast DDS");
  cmd->add_option("--frames", o->frames, "Frames per run")->capture_default_str();
  cmd->add_option("--rates", o->rates, "Send rates to try, Hz (0 = as fast as possible)")->capture_default_str();
  cmd->add_flag("--udp", [o](int64_t) { o->shared_memory = false; }, "UDP on loopback instead of shared memory");
  cmd->add_flag("--sender", o->sender)->group("");  // internal: the sending process
  cmd->add_option("--sender-rate", o->sender_rate)->group("");
  cmd->callback([o] {
    namespace mw = macsi::middleware;
    if (o->sender) {
      mw::ParticipantConfig pc;
      pc.transport.shared_memory = o->shared_memory;
      mw::Participant p("bench_sender", pc);
      mw::StreamSendConfig c;
      c.frames = o->frames;
      c.rate_hz = o->sender_rate;
      mw::SendFrames(p, c);
      ::sleep(1);  // the receiver drains before this participant leaves
      return;
    }
    // a private domain: the benchmark sees only its own sender
    ::setenv("MACSI_DOMAIN_ID", std::to_string(1 + ::getpid() % 230).c_str(), 1);
    nlohmann::json out;
    out["frame"] = {{"width", 640}, {"height", 480}, {"bytes", 640 * 480 * 3 + 640 * 480 * 4},
                    {"transport", o->shared_memory ? "shared memory (64 MB segment)" : "UDP loopback"}};
    for (double rate : o->rates) out["runs"].push_back(RunOne(*o, rate));
    std::printf("%s\n", out.dump(2).c_str());
  });
}

}  // namespace macsi::apps
