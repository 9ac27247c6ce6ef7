#pragma once
/// Errors and invariant checks.
///
/// Bad input or configuration throws macsi::Error with a precise message (file, key, value,
/// what was expected). Broken invariants throw macsi::InternalError via MACSI_CHECK. Expected
/// outcomes (a failed grasp, a lost track) are return values, never exceptions.

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace macsi {

/// Bad user input: a malformed file, an unknown key, an impossible request.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// A broken internal invariant (a bug in macsi, not in the input).
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& what) : std::logic_error(what) {}
};

namespace internal {
template <typename... Args>
std::string Concat(Args&&... args) {
  std::ostringstream os;
  (os << ... << std::forward<Args>(args));
  return os.str();
}
}  // namespace internal

/// Throws macsi::Error whose message is the concatenation of the arguments.
template <typename... Args>
[[noreturn]] void Fail(Args&&... args) {
  throw Error(internal::Concat(std::forward<Args>(args)...));
}

}  // namespace macsi

/// Always-on invariant check; the remaining arguments are streamed into the message.
#define MACSI_CHECK(cond, ...)                                                             \
  do {                                                                                     \
    if (!(cond)) {                                                                         \
      throw ::macsi::InternalError(::macsi::internal::Concat(                              \
          __FILE__, ":", __LINE__, ": check failed: " #cond " " __VA_OPT__(, ) __VA_ARGS__)); \
    }                                                                                      \
  } while (false)
