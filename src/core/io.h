// File output that never leaves a half-written file, and checksummed binary
// records for checkpoints.
#ifndef QPOLE_CORE_IO_H_
#define QPOLE_CORE_IO_H_

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/error.h"

namespace qpole {

// Writes `contents` to `path` atomically: to a temporary file in the same
// directory, flushed, then renamed over `path`. Throws Error on failure and
// removes the temporary file.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view contents);

// Reads a whole file. Throws Error naming the path if it cannot be read.
std::string ReadFile(const std::filesystem::path& path);

// Creates `dir` (and parents) and checks it is writable. Throws Error naming
// the directory otherwise.
void EnsureWritableDirectory(const std::filesystem::path& dir);

// CRC-32C (Castagnoli) of `data`.
uint32_t Crc32c(std::string_view data);

// Little-endian binary encoder for checkpoints.
class BinaryWriter {
 public:
  template <typename T>
  void Put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const char* p = reinterpret_cast<const char*>(&value);
    buffer_.append(p, sizeof(T));
  }
  template <typename T>
  void PutVector(const std::vector<T>& values) {
    Put<uint64_t>(values.size());
    PutArray(values.data(), values.size());
  }
  template <typename T>
  void PutArray(const T* data, size_t n) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (n == 0) return;  // data may be null for an empty array
    buffer_.append(reinterpret_cast<const char*>(data), n * sizeof(T));
  }
  void PutString(std::string_view s) {
    Put<uint64_t>(s.size());
    buffer_.append(s.data(), s.size());
  }
  const std::string& buffer() const { return buffer_; }

 private:
  std::string buffer_;
};

// Decoder matching BinaryWriter. Every read is bounds-checked; running past
// the end throws Error("<what>: truncated").
class BinaryReader {
 public:
  BinaryReader(std::string_view data, std::string what)
      : data_(data), what_(std::move(what)) {}
  template <typename T>
  T Get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    Need(sizeof(T));
    std::memcpy(&value, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  template <typename T>
  std::vector<T> GetVector(uint64_t max_elements = UINT64_MAX) {
    uint64_t n = Get<uint64_t>();
    if (n > max_elements || n > (data_.size() - pos_) / sizeof(T)) {
      throw Error(what_ + ": corrupt (vector length " + std::to_string(n) + ")");
    }
    std::vector<T> v(n);
    GetArray(v.data(), n);
    return v;
  }
  template <typename T>
  void GetArray(T* out, size_t n) {
    Need(n * sizeof(T));
    if (n == 0) return;  // out may be null (an empty vector's data()); memcpy forbids it
    std::memcpy(out, data_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  std::string GetString() {
    uint64_t n = Get<uint64_t>();
    Need(n);
    std::string s(data_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  bool AtEnd() const { return pos_ == data_.size(); }
  const std::string& what() const { return what_; }

 private:
  void Need(size_t n) {
    if (data_.size() - pos_ < n) throw Error(what_ + ": truncated");
  }
  std::string_view data_;
  size_t pos_ = 0;
  std::string what_;
};

// A checksummed file: magic (8 bytes), format version (u32), payload length
// (u64), payload, CRC-32C of everything before it (u32).
void WriteChecksummedFile(const std::filesystem::path& path,
                          std::string_view magic8, uint32_t version,
                          std::string_view payload);
// Reads and verifies a file written by WriteChecksummedFile. Throws Error
// naming the path when it is missing, of another kind or version, truncated,
// or fails its checksum.
std::string ReadChecksummedFile(const std::filesystem::path& path,
                                std::string_view magic8, uint32_t version);

}  // namespace qpole

#endif  // QPOLE_CORE_IO_H_
