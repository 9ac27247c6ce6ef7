#pragma once
/// One field list per config struct, read from and written to YAML.
///
/// A config struct declares its fields once:
///   template <typename Archive>
///   void Serialize(Archive* a) { a->Visit("max_tracks", &max_tracks); a->Visit("lk", &lk); }
/// Nested structs with their own Serialize become nested YAML maps. LoadConfig() reads a node
/// strictly (an unknown or misspelt key is an error naming its path); ConfigToYaml() writes the
/// resolved values, so that a run can store the exact config it used. Algorithms never see YAML.

#include <string>
#include <type_traits>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "macsi/common/yaml_reader.h"

namespace macsi::perception {

namespace internal {
template <typename T, typename Archive>
concept HasSerialize = requires(T t, Archive* a) { t.Serialize(a); };

class YamlLoadArchive {
 public:
  explicit YamlLoadArchive(YamlReader* reader) : reader_(reader) {}

  template <typename T>
  void Visit(const char* key, T* value) {
    if constexpr (HasSerialize<T, YamlLoadArchive>) {
      YamlReader child = reader_->Child(key);
      YamlLoadArchive sub(&child);
      value->Serialize(&sub);
      child.Finish();
    } else {
      reader_->Read(key, value);
    }
  }

 private:
  YamlReader* reader_;
};

class YamlSaveArchive {
 public:
  explicit YamlSaveArchive(YAML::Emitter* out) : out_(out) {}

  template <typename T>
  void Visit(const char* key, T* value) {
    *out_ << YAML::Key << key << YAML::Value;
    if constexpr (HasSerialize<T, YamlSaveArchive>) {
      *out_ << YAML::BeginMap;
      value->Serialize(this);
      *out_ << YAML::EndMap;
    } else {
      *out_ << *value;
    }
  }

 private:
  YAML::Emitter* out_;
};
}  // namespace internal

/// Reads a config from a YAML map; absent keys keep their in-class defaults, unknown keys throw
/// macsi::Error with `context` (e.g. the file name) and the key path.
template <typename Config>
Config LoadConfig(const YAML::Node& node, const std::string& context, Config config = Config{}) {
  YamlReader reader(node, context);
  internal::YamlLoadArchive archive(&reader);
  config.Serialize(&archive);
  reader.Finish();
  return config;
}

/// The config as a YAML document (every field, resolved values).
template <typename Config>
std::string ConfigToYaml(Config config) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  internal::YamlSaveArchive archive(&out);
  config.Serialize(&archive);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace macsi::perception
