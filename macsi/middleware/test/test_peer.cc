// A helper process for the middleware tests:
//   test_peer send   --frames N --rate HZ [--keep-all]   sends test RGB-D frames
//   test_peer recv   --frames N [--idle S]               receives, checks, prints a summary
//   test_peer idle   --name NAME                         a participant that waits for SIGTERM
//   test_peer node   TYPE [--name N] [--config FILE]     runs a registered node
// Exit status 0 on success. The domain comes from MACSI_DOMAIN_ID.
#include <cstdio>
#include <cstring>
#include <string>

#include <spdlog/spdlog.h>

#include "macsi/middleware/node.h"
#include "macsi/middleware/stream_bench.h"

namespace mw = macsi::middleware;

namespace {
std::string Arg(int argc, char** argv, const char* name, const std::string& fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return argv[i + 1];
  return fallback;
}
bool Flag(int argc, char** argv, const char* name) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return true;
  return false;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const std::string mode = argv[1];
  try {
    if (mode == "node") {
      mw::NodeRegistry registry;
      mw::AddMiddlewareNodes(registry);
      const std::string type = argc > 2 ? argv[2] : "";
      return mw::RunNode(type, registry.Get(type), Arg(argc, argv, "--config", ""), Arg(argc, argv, "--name", ""));
    }
    mw::StopSignals stop;
    mw::ParticipantConfig pc;
    if (const std::string cfg = Arg(argc, argv, "--config", ""); !cfg.empty()) {
      macsi::YamlReader r(macsi::LoadYamlFile(cfg)["middleware"], cfg + ": middleware");
      mw::ReadParticipantConfig(r, &pc);
    }
    if (mode == "send") {
      mw::Participant p("sender", pc);
      mw::StreamSendConfig c;
      c.frames = std::stoi(Arg(argc, argv, "--frames", "90"));
      c.rate_hz = std::stod(Arg(argc, argv, "--rate", "30"));
      c.keep_all = Flag(argc, argv, "--keep-all");
      c.wait_subscriber_s = std::stod(Arg(argc, argv, "--wait", "20"));
      const int sent = mw::SendFrames(p, c);
      std::printf("sent %d\n", sent);
      std::fflush(stdout);
      stop.Wait(std::stod(Arg(argc, argv, "--linger", "3")));  // let the reader drain before leaving
      return sent == c.frames ? 0 : 1;
    }
    if (mode == "recv") {
      mw::Participant p("receiver", pc);
      const int frames = std::stoi(Arg(argc, argv, "--frames", "90"));
      const mw::StreamReceiveResult r =
          mw::ReceiveFrames(p, frames, std::stod(Arg(argc, argv, "--idle", "20")), Flag(argc, argv, "--keep-all"),
                            std::stoul(Arg(argc, argv, "--max-bytes", "67108864")));
      const double rate = r.received > 1 ? (r.received - 1) / (r.last_s - r.first_s) : 0;
      std::printf("received %lld in_order %lld corrupt %lld dropped %lld rejected %lld p50_ms %.3f p99_ms %.3f hz %.1f\n",
                  static_cast<long long>(r.received), static_cast<long long>(r.in_order),
                  static_cast<long long>(r.corrupt), static_cast<long long>(r.dropped),
                  static_cast<long long>(r.rejected), r.Percentile(0.5), r.Percentile(0.99), rate);
      return r.received == frames && r.corrupt == 0 ? 0 : 1;
    }
    if (mode == "idle") {
      mw::Participant p(Arg(argc, argv, "--name", "idle"), pc);
      std::printf("ready\n");
      std::fflush(stdout);
      while (!stop.Wait(1)) {
      }
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "test_peer: %s\n", e.what());
    return 2;
  }
  std::fprintf(stderr, "test_peer: unknown mode %s\n", mode.c_str());
  return 2;
}
