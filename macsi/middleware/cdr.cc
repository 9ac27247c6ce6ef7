#include "macsi/middleware/cdr.h"

#include "macsi/common/error.h"

namespace macsi::middleware {

void CdrWriter::Header() {
  MACSI_CHECK(pos_ == 0, "the CDR header comes first");
  const uint8_t header[kCdrHeaderBytes] = {0x00, 0x01, 0x00, 0x00};  // CDR_LE, no options
  Put(header, sizeof header);
  origin_ = pos_;
}

void CdrWriter::Put(const void* p, size_t n) {
  if (buffer_) {
    MACSI_CHECK(pos_ + n <= capacity_, "CDR buffer overflow at ", pos_, " + ", n, " > ", capacity_);
    std::memcpy(buffer_ + pos_, p, n);
  }
  pos_ += n;
}

void CdrWriter::Zero(size_t n) {
  MACSI_CHECK(pos_ + n <= capacity_, "CDR buffer overflow at ", pos_, " + ", n, " > ", capacity_);
  std::memset(buffer_ + pos_, 0, n);
  pos_ += n;
}

void CdrWriter::String(std::string_view s) {
  // length counts the terminating NUL
  Primitive<uint32_t>(static_cast<uint32_t>(s.size() + 1));
  Put(s.data(), s.size());
  const char nul = 0;
  Put(&nul, 1);
}

void CdrWriter::Bytes(const void* data, size_t n) {
  Primitive<uint32_t>(static_cast<uint32_t>(n));
  if (n) Put(data, n);
}

void CdrWriter::StringSequence(const std::vector<std::string>& v) {
  Primitive<uint32_t>(static_cast<uint32_t>(v.size()));
  for (const std::string& s : v) String(s);
}

bool CdrReader::Header() {
  if (size_ < kCdrHeaderBytes) return Reject("shorter than the 4-byte CDR encapsulation header");
  if (data_[0] != 0x00 || data_[1] != 0x01)
    return Reject("unsupported CDR encapsulation (only little-endian plain CDR is accepted)");
  pos_ = origin_ = kCdrHeaderBytes;
  return true;
}

bool CdrReader::Reject(const std::string& why) {
  if (error_.empty()) error_ = why;
  return false;
}

bool CdrReader::Align(size_t a, const char* field) {
  if (!ok()) return false;
  const size_t pad = (a - (pos_ - origin_) % a) % a;
  if (pad > size_ - pos_) return Reject(std::string("truncated before field '") + field + "'");
  pos_ += pad;
  return true;
}

bool CdrReader::Need(size_t n, const char* field) {
  if (!ok()) return false;
  if (n > size_ - pos_)
    return Reject(std::string("truncated in field '") + field + "' (" + std::to_string(n) + " bytes needed, " +
                  std::to_string(size_ - pos_) + " left)");
  return true;
}

bool CdrReader::Bool(bool* v, const char* field) {
  uint8_t b = 0;
  if (!Primitive(&b, field)) return false;
  if (b > 1) return Reject(std::string("field '") + field + "': boolean byte " + std::to_string(b));
  *v = b != 0;
  return true;
}

bool CdrReader::String(std::string* s, const char* field, size_t max_length) {
  uint32_t n = 0;
  if (!Primitive(&n, field)) return false;
  if (n == 0) return Reject(std::string("field '") + field + "': string length 0 (no terminating NUL)");
  if (n - 1 > max_length)
    return Reject(std::string("field '") + field + "': string of " + std::to_string(n - 1) + " characters exceeds " +
                  std::to_string(max_length));
  if (!Need(n, field)) return false;
  if (data_[pos_ + n - 1] != 0) return Reject(std::string("field '") + field + "': string not NUL-terminated");
  s->assign(reinterpret_cast<const char*>(data_ + pos_), n - 1);
  pos_ += n;
  return true;
}

bool CdrReader::BytesView(const uint8_t** data, size_t* n, const char* field, size_t max_bytes) {
  uint32_t count = 0;
  if (!SequenceLength(&count, 1, field, max_bytes)) return false;
  *data = data_ + pos_;
  *n = count;
  pos_ += count;
  return true;
}

bool CdrReader::Bytes(std::vector<uint8_t>* out, const char* field, size_t max_bytes) {
  const uint8_t* p = nullptr;
  size_t n = 0;
  if (!BytesView(&p, &n, field, max_bytes)) return false;
  out->assign(p, p + n);
  return true;
}

bool CdrReader::StringSequence(std::vector<std::string>* v, const char* field, size_t max_count) {
  uint32_t n = 0;
  if (!SequenceLength(&n, 5, field, max_count)) return false;  // a string takes >= 5 bytes
  v->clear();
  v->reserve(n);
  for (uint32_t i = 0; i < n; ++i) {
    std::string s;
    if (!String(&s, field)) return false;
    v->push_back(std::move(s));
  }
  return true;
}

bool CdrReader::SequenceLength(uint32_t* count, size_t min_element_bytes, const char* field, size_t max_count) {
  if (!Primitive(count, field)) return false;
  if (*count > max_count)
    return Reject(std::string("field '") + field + "': " + std::to_string(*count) + " elements exceed the limit " +
                  std::to_string(max_count));
  if (static_cast<uint64_t>(*count) * min_element_bytes > size_ - pos_)
    return Reject(std::string("field '") + field + "': " + std::to_string(*count) +
                  " elements announced but only " + std::to_string(size_ - pos_) + " bytes left");
  return true;
}

}  // namespace macsi::middleware
