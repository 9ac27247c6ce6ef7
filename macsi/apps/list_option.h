#pragma once
/// Comma-separated list options of the command line ("--objects a,b,c").

#include <sstream>
#include <string>
#include <vector>

namespace macsi::apps {

/// The items of a comma-separated list, empty items dropped ("a,,b," -> {a, b}).
inline std::vector<std::string> SplitList(const std::string& text, char separator = ',') {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, separator))
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace macsi::apps
