// Two "hosts" on this machine: network namespaces joined by a veth pair, one process in each,
// multi-host transport configured explicitly (no shared memory, unicast peers). Skipped with a
// message where network namespaces cannot be created.
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

#include "macsi/middleware/process.h"
#include "macsi/middleware/test/test_util.h"

namespace macsi::middleware {
namespace {

using testing::PeerPath;
using testing::ReadText;
using testing::ScratchDir;
using testing::UseOwnDomain;

int Sh(const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()); }

// Creates namespaces a and b with a veth pair 10.231.<k>.1 <-> .2; removes them on destruction.
class TwoHosts {
 public:
  TwoHosts() {
    const std::string id = std::to_string(::getpid() % 100000);
    a_ = "macsi_a" + id;
    b_ = "macsi_b" + id;
    const int k = static_cast<int>(::getpid() % 250) + 1;
    ip_a_ = "10.231." + std::to_string(k) + ".1";
    ip_b_ = "10.231." + std::to_string(k) + ".2";
    const std::string va = "mva" + id, vb = "mvb" + id;
    ok_ = Sh("ip netns add " + a_) == 0 && Sh("ip netns add " + b_) == 0 &&
          Sh("ip link add " + va + " type veth peer name " + vb) == 0 &&
          Sh("ip link set " + va + " netns " + a_) == 0 && Sh("ip link set " + vb + " netns " + b_) == 0 &&
          Sh("ip -n " + a_ + " addr add " + ip_a_ + "/24 dev " + va) == 0 &&
          Sh("ip -n " + b_ + " addr add " + ip_b_ + "/24 dev " + vb) == 0 &&
          Sh("ip -n " + a_ + " link set " + va + " up") == 0 && Sh("ip -n " + b_ + " link set " + vb + " up") == 0 &&
          Sh("ip -n " + a_ + " link set lo up") == 0 && Sh("ip -n " + b_ + " link set lo up") == 0;
  }
  ~TwoHosts() {
    Sh("ip netns del " + a_);  // deleting a namespace deletes its end of the veth pair, and so the pair
    Sh("ip netns del " + b_);
  }
  bool ok() const { return ok_; }
  std::string a_, b_, ip_a_, ip_b_;

 private:
  bool ok_ = false;
};

std::string MultiHostConfig(const std::string& self, const std::string& peer) {
  return "middleware:\n  transport:\n    loopback_only: false\n    interfaces: [" + self + "]\n    peers: [" + peer +
         "]\n    shared_memory: false\n";
}

TEST(MultiHost, RgbdStreamCrossesAVethPairBetweenNamespaces) {
  if (::geteuid() != 0 || Sh("command -v ip") != 0) GTEST_SKIP() << "needs root and iproute2 for network namespaces";
  TwoHosts hosts;
  if (!hosts.ok()) GTEST_SKIP() << "network namespaces with a veth pair are not permitted here";
  UseOwnDomain();
  const auto dir = ScratchDir("multihost");
  std::ofstream(dir / "a.yaml") << MultiHostConfig(hosts.ip_a_, hosts.ip_b_);
  std::ofstream(dir / "b.yaml") << MultiHostConfig(hosts.ip_b_, hosts.ip_a_);
  ChildProcess receiver({"/usr/sbin/ip", "netns", "exec", hosts.a_, PeerPath(), "recv", "--frames", "20", "--idle",
                         "20", "--config", (dir / "a.yaml").string()},
                        dir / "receiver.log");
  ChildProcess sender({"/usr/sbin/ip", "netns", "exec", hosts.b_, PeerPath(), "send", "--frames", "20", "--rate", "10", "--linger", "8",
                       "--config", (dir / "b.yaml").string()},
                      dir / "sender.log");
  EXPECT_EQ(receiver.Wait(45), 0) << ReadText(dir / "receiver.log");
  EXPECT_EQ(sender.Wait(15), 0) << ReadText(dir / "sender.log");
  const std::string log = ReadText(dir / "receiver.log");
  EXPECT_NE(log.find("received 20 in_order 20 corrupt 0"), std::string::npos) << log;
  std::printf("%s", log.c_str());
}

TEST(MultiHost, LoopbackOnlyDefaultDoesNotReachTheOtherHost) {
  if (::geteuid() != 0 || Sh("command -v ip") != 0) GTEST_SKIP() << "needs root and iproute2 for network namespaces";
  TwoHosts hosts;
  if (!hosts.ok()) GTEST_SKIP() << "network namespaces with a veth pair are not permitted here";
  UseOwnDomain();
  const auto dir = ScratchDir("multihost_default");
  // the receiver asks for the other host explicitly, the sender keeps the loopback-only default
  std::ofstream(dir / "a.yaml") << MultiHostConfig(hosts.ip_a_, hosts.ip_b_);
  std::ofstream(dir / "b.yaml") << "middleware:\n  transport:\n    shared_memory: false\n";
  ChildProcess receiver({"/usr/sbin/ip", "netns", "exec", hosts.a_, PeerPath(), "recv", "--frames", "1", "--idle",
                         "6", "--config", (dir / "a.yaml").string()},
                        dir / "receiver.log");
  ChildProcess sender({"/usr/sbin/ip", "netns", "exec", hosts.b_, PeerPath(), "send", "--frames", "5", "--rate", "5", "--wait", "5",
                       "--config", (dir / "b.yaml").string()},
                      dir / "sender.log");
  sender.Wait(30);
  EXPECT_EQ(receiver.Wait(30), 1) << ReadText(dir / "receiver.log");
  EXPECT_NE(ReadText(dir / "receiver.log").find("received 0 "), std::string::npos);
}

}  // namespace
}  // namespace macsi::middleware
