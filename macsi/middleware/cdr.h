#pragma once
/// Classic CDR (OMG XCDR1, "PLAIN_CDR"), little endian, as ROS 2 and Fast DDS put it on the wire
/// and as rosbag2 stores it: a 4-byte encapsulation header {0x00, 0x01, 0x00, 0x00}, then the
/// fields, each primitive aligned to its size (at most 8) counted from the end of the header.
///
/// CdrWriter counts (no buffer) or writes (into a caller's buffer of the counted size), so a
/// message is encoded straight into a DDS payload without an intermediate copy. CdrReader checks
/// every length against the bytes left and never allocates more than the message can hold:
/// malformed input is a return value (ok() false, error() says which field), never a crash.

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace macsi::middleware {

/// Bytes of the encapsulation header in front of every CDR payload.
inline constexpr size_t kCdrHeaderBytes = 4;

class CdrWriter {
 public:
  /// Counting mode: nothing is written, size() tells the bytes needed.
  CdrWriter() = default;
  /// Writing mode into buffer[0, capacity); writing past capacity is a bug (checked).
  CdrWriter(uint8_t* buffer, size_t capacity) : buffer_(buffer), capacity_(capacity) {}

  /// Writes the little-endian CDR encapsulation header; call once, first.
  void Header();

  template <typename T>
  void Primitive(T v) {
    static_assert(std::is_arithmetic_v<T>);
    Align(sizeof(T));
    Put(&v, sizeof(T));
  }
  void Bool(bool v) { Primitive<uint8_t>(v ? 1 : 0); }
  void String(std::string_view s);
  /// A sequence<octet> (or any plain bytes under a sequence length).
  void Bytes(const void* data, size_t n);
  template <typename T>
  void PrimitiveSequence(const std::vector<T>& v) {
    Primitive<uint32_t>(static_cast<uint32_t>(v.size()));
    PrimitiveArray(v.data(), v.size());
  }
  template <typename T>
  void PrimitiveArray(const T* v, size_t n) {
    if (n == 0) return;
    Align(sizeof(T));
    Put(v, n * sizeof(T));
  }
  void StringSequence(const std::vector<std::string>& v);

  size_t size() const { return pos_; }
  bool counting() const { return buffer_ == nullptr; }

 private:
  void Align(size_t a) {
    const size_t pad = (a - (pos_ - origin_) % a) % a;
    if (pad == 0) return;
    if (buffer_) Zero(pad);
    else pos_ += pad;
  }
  void Put(const void* p, size_t n);
  void Zero(size_t n);

  uint8_t* buffer_ = nullptr;
  size_t capacity_ = 0;
  size_t pos_ = 0;
  size_t origin_ = 0;  // alignment origin: the end of the encapsulation header
};

class CdrReader {
 public:
  CdrReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  /// Reads and checks the encapsulation header (CDR little endian; big endian is refused).
  bool Header();

  template <typename T>
  bool Primitive(T* v, const char* field) {
    static_assert(std::is_arithmetic_v<T>);
    if (!Align(sizeof(T), field) || !Need(sizeof(T), field)) return false;
    std::memcpy(v, data_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool Bool(bool* v, const char* field);
  /// A string of at most max_length characters.
  bool String(std::string* s, const char* field, size_t max_length = 1 << 20);
  /// A sequence<octet> of at most max_bytes bytes.
  bool Bytes(std::vector<uint8_t>* out, const char* field, size_t max_bytes);
  /// The length and position of a sequence<octet> without copying (for zero-copy consumers).
  bool BytesView(const uint8_t** data, size_t* n, const char* field, size_t max_bytes);
  template <typename T>
  bool PrimitiveSequence(std::vector<T>* v, const char* field, size_t max_count = 1 << 20) {
    uint32_t n = 0;
    if (!SequenceLength(&n, sizeof(T), field, max_count)) return false;
    v->resize(n);
    return PrimitiveArray(v->data(), n, field);
  }
  template <typename T>
  bool PrimitiveArray(T* v, size_t n, const char* field) {
    if (n == 0) return true;
    if (!Align(sizeof(T), field) || !Need(n * sizeof(T), field)) return false;
    std::memcpy(v, data_ + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return true;
  }
  bool StringSequence(std::vector<std::string>* v, const char* field, size_t max_count = 1 << 16);
  /// Reads a sequence length and checks that count elements of at least min_element_bytes each
  /// fit in the bytes left and that count <= max_count.
  bool SequenceLength(uint32_t* count, size_t min_element_bytes, const char* field, size_t max_count);

  /// Records a semantic error (e.g. "step < width * 3") found by the caller.
  bool Reject(const std::string& why);

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  size_t position() const { return pos_; }
  size_t remaining() const { return size_ - pos_; }

 private:
  bool Align(size_t a, const char* field);
  bool Need(size_t n, const char* field);

  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  size_t origin_ = 0;
  std::string error_;
};

/// Encodes a message with `void Write(CdrWriter&, const Msg&)` into a fresh byte vector,
/// encapsulation header included (the bytes a DDS payload or a rosbag2 row holds).
template <typename Msg>
std::vector<uint8_t> EncodeCdr(const Msg& m) {
  CdrWriter count;
  count.Header();
  Write(count, m);
  std::vector<uint8_t> out(count.size());
  CdrWriter w(out.data(), out.size());
  w.Header();
  Write(w, m);
  return out;
}

/// Decodes bytes written by EncodeCdr; false (and *error) on malformed input or trailing
/// garbage beyond the alignment padding.
template <typename Msg>
bool DecodeCdr(const uint8_t* data, size_t size, Msg* m, std::string* error) {
  CdrReader r(data, size);
  if (r.Header()) Read(r, m);
  if (r.ok() && r.remaining() > 8) r.Reject("trailing bytes after the message");
  if (!r.ok() && error) *error = r.error();
  return r.ok();
}
template <typename Msg>
bool DecodeCdr(const std::vector<uint8_t>& bytes, Msg* m, std::string* error) {
  return DecodeCdr(bytes.data(), bytes.size(), m, error);
}

}  // namespace macsi::middleware
