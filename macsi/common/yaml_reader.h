#pragma once
/// Strict YAML reading for config structs: every key read is typed and checked, and keys nobody
/// read are an error naming the file, the key path and the keys that were expected.
///
/// Usage, in a config's Read function:
///   YamlReader r(node, "scene.yaml");
///   r.Read("seed", &cfg.seed);
///   r.Finish();   // throws on unknown keys
/// Algorithms never see YAML: only these Read functions do.

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "macsi/common/error.h"

namespace macsi {

/// Parses a YAML file; a syntax error becomes macsi::Error "file:line:col: message".
YAML::Node LoadYamlFile(const std::filesystem::path& path);
YAML::Node LoadYamlString(const std::string& text, const std::string& context);

class YamlReader {
 public:
  /// context names the node in messages, e.g. "scene.yaml: objects[2]".
  YamlReader(YAML::Node node, std::string context);

  /// Reads key into *value if present (keeps the default otherwise).
  template <typename T>
  bool Read(const std::string& key, T* value) {
    expected_.insert(key);
    if (!node_.IsMap() || !node_[key]) return false;
    try {
      *value = node_[key].as<T>();
    } catch (const YAML::Exception&) {
      Fail(context_, ": key '", key, "' has an invalid value '", Dump(node_[key]), "' (expected ",
           TypeName<T>(), ")");
    }
    return true;
  }

  /// Reads key into *value; an absent key is an error.
  template <typename T>
  void Require(const std::string& key, T* value) {
    if (!Read(key, value)) Fail(context_, ": missing required key '", key, "'");
  }

  bool Has(const std::string& key) const { return node_.IsMap() && node_[key]; }
  /// A sub-reader for a map or sequence under key; marks key as known.
  YamlReader Child(const std::string& key);
  /// Calls read(sub) with a sub-reader for the node under key when there is one. The key is
  /// known either way, so the unknown-key message lists it beside the scalar keys.
  template <typename F>
  bool Section(const std::string& key, F&& read) {
    expected_.insert(key);
    if (!Has(key)) return false;
    YamlReader sub = Child(key);
    read(sub);
    return true;
  }
  /// Elements of a sequence node under key (empty if absent); marks key as known.
  std::vector<YamlReader> Sequence(const std::string& key);

  /// Throws if the node holds keys that were never read or declared with Allow().
  void Finish() const;
  void Allow(const std::string& key) { expected_.insert(key); }

  const YAML::Node& node() const { return node_; }
  const std::string& context() const { return context_; }

 private:
  static std::string Dump(const YAML::Node& n);
  template <typename T>
  static const char* TypeName() {
    if constexpr (std::is_same_v<T, bool>) return "true or false";
    else if constexpr (std::is_integral_v<T>) return "an integer";
    else if constexpr (std::is_floating_point_v<T>) return "a number";
    else if constexpr (std::is_same_v<T, std::string>) return "a string";
    else return "a value of the documented type";
  }

  YAML::Node node_;
  std::string context_;
  std::set<std::string> expected_;
};

}  // namespace macsi
