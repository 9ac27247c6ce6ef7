#include "macsi/common/yaml_reader.h"

#include <sstream>

#include "macsi/common/file_io.h"

namespace macsi {

YAML::Node LoadYamlString(const std::string& text, const std::string& context) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    Fail(context, ":", e.mark.line + 1, ":", e.mark.column + 1, ": malformed YAML: ", e.msg);
  }
}

YAML::Node LoadYamlFile(const std::filesystem::path& path) {
  return LoadYamlString(ReadFile(path), path.string());
}

YamlReader::YamlReader(YAML::Node node, std::string context)
    : node_(std::move(node)), context_(std::move(context)) {
  if (node_ && !node_.IsNull() && !node_.IsMap() && !node_.IsSequence() && !node_.IsScalar())
    Fail(context_, ": unexpected YAML node");
}

YamlReader YamlReader::Child(const std::string& key) {
  expected_.insert(key);
  YAML::Node child = node_.IsMap() ? node_[key] : YAML::Node();
  return YamlReader(child, context_ + ": " + key);
}

std::vector<YamlReader> YamlReader::Sequence(const std::string& key) {
  expected_.insert(key);
  std::vector<YamlReader> out;
  if (!node_.IsMap() || !node_[key]) return out;
  const YAML::Node seq = node_[key];
  if (!seq.IsSequence()) Fail(context_, ": key '", key, "' must be a list");
  for (size_t i = 0; i < seq.size(); ++i)
    out.emplace_back(seq[i], context_ + ": " + key + "[" + std::to_string(i) + "]");
  return out;
}

void YamlReader::Finish() const {
  if (!node_ || node_.IsNull()) return;
  if (!node_.IsMap()) Fail(context_, ": expected a map of keys, got '", Dump(node_), "'");
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (expected_.count(key)) continue;
    std::ostringstream known;
    for (const auto& k : expected_) known << (known.tellp() > 0 ? ", " : "") << k;
    Fail(context_, ": unknown key '", key, "' (known keys: ", known.str(), ")");
  }
}

std::string YamlReader::Dump(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

}  // namespace macsi
