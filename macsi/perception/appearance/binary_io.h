#pragma once
/// Little-endian binary writing and bounds-checked reading for the model file. A read past the
/// end throws macsi::Error naming the context and the byte offset, so a truncated file gives a
/// clear message instead of garbage.

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "macsi/common/error.h"

namespace macsi::appearance {

class BinaryWriter {
 public:
  template <typename T>
  void Put(T value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const size_t at = bytes_.size();
    bytes_.resize(at + sizeof(T));
    std::memcpy(bytes_.data() + at, &value, sizeof(T));
  }
  void PutBytes(const void* data, size_t n) {
    bytes_.append(static_cast<const char*>(data), n);
  }
  void PutString(std::string_view s) {
    Put<uint32_t>(static_cast<uint32_t>(s.size()));
    PutBytes(s.data(), s.size());
  }
  template <typename T>
  void PutVector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    Put<uint64_t>(v.size());
    if (!v.empty()) PutBytes(v.data(), v.size() * sizeof(T));
  }
  std::string& bytes() { return bytes_; }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class BinaryReader {
 public:
  BinaryReader(std::string_view bytes, std::string context)
      : bytes_(bytes), context_(std::move(context)) {}

  template <typename T>
  T Get(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    Need(sizeof(T), what);
    T value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  std::string GetString(const char* what) {
    const uint32_t n = Get<uint32_t>(what);
    Need(n, what);
    std::string s(bytes_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  template <typename T>
  std::vector<T> GetVector(const char* what) {
    const uint64_t n = Get<uint64_t>(what);
    if (n > (bytes_.size() - pos_) / sizeof(T)) Truncated(n * sizeof(T), what);
    std::vector<T> v(n);
    if (n) std::memcpy(v.data(), bytes_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  /// Throws unless value <= limit (a count or id that would index out of range).
  void CheckAtMost(uint64_t value, uint64_t limit, const char* what) const {
    if (value > limit)
      Fail(context_, ": corrupt model: ", what, " = ", value, " exceeds ", limit, " at byte ", pos_);
  }
  /// Throws unless index < size (an id that must name an existing element).
  void CheckIndex(uint64_t index, uint64_t size, const char* what) const {
    if (index >= size)
      Fail(context_, ": corrupt model: ", what, " = ", index, " is not below ", size, " at byte ", pos_);
  }
  size_t position() const { return pos_; }
  size_t remaining() const { return bytes_.size() - pos_; }
  const std::string& context() const { return context_; }

 private:
  void Need(size_t n, const char* what) {
    if (n > bytes_.size() - pos_) Truncated(n, what);
  }
  [[noreturn]] void Truncated(size_t n, const char* what) const {
    Fail(context_, ": truncated model: needs ", n, " more bytes for ", what, " at byte ", pos_,
         " but only ", bytes_.size() - pos_, " remain");
  }

  std::string_view bytes_;
  std::string context_;
  size_t pos_ = 0;
};

}  // namespace macsi::appearance
