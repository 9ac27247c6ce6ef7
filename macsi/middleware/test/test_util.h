#pragma once
// Helpers of the multi-process middleware tests: a private DDS domain per test process,
// the helper peer's path, scratch folders.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace macsi::middleware::testing {

/// A domain id from the process id, exported as MACSI_DOMAIN_ID for this process and its
/// children: concurrent tests do not see each other.
inline int UseOwnDomain() {
  const int d = 1 + static_cast<int>(::getpid() % 230);
  ::setenv("MACSI_DOMAIN_ID", std::to_string(d).c_str(), 1);
  return d;
}

inline std::string PeerPath() { return MACSI_MW_PEER; }

/// An empty scratch folder under the build tree for this test.
inline std::filesystem::path ScratchDir(const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::path(MACSI_MW_BINARY_DIR) / "test_out" / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace macsi::middleware::testing
