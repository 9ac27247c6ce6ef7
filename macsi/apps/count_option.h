#pragma once
/// Counting options of the command line (--steps, --seeds, --jobs, ...): a whole number no less
/// than a minimum, with a message that says so ("--steps: must be a whole number >= 1, not '0'").

#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

namespace macsi::apps {

inline CLI::Validator AtLeast(long min) {
  return CLI::Validator(
      [min](std::string& text) -> std::string {
        char* end = nullptr;
        const long v = std::strtol(text.c_str(), &end, 10);
        if (text.empty() || *end != '\0' || v < min)
          return "must be a whole number >= " + std::to_string(min) + ", not '" + text + "'";
        return {};
      },
      "INT>=" + std::to_string(min));
}

}  // namespace macsi::apps
