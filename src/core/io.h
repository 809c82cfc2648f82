// File output that never leaves a half-written file, and checksummed binary
// records for checkpoints.
#ifndef QPOLE_CORE_IO_H_
#define QPOLE_CORE_IO_H_

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/error.h"
#include "core/random.h"

namespace qpole {

// Writes `contents` to `path` atomically and durably: to a temporary file in
// the same directory (".NAME.tmp.HOST.PID.N"), fsynced, renamed over `path`,
// then the directory fsynced so that the rename survives a power cut. Throws
// Error on failure, closing and removing the temporary file. Temporary files
// of `path` left by a process of this host that no longer runs (a crash, a
// kill -9) are removed first.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view contents);

// Reads a whole file. Throws Error naming the path if it cannot be read.
std::string ReadFile(const std::filesystem::path& path);

// Creates `dir` (and parents) and checks it is writable. Throws Error naming
// the directory otherwise.
void EnsureWritableDirectory(const std::filesystem::path& dir);

// CRC-32C (Castagnoli) of `data`.
uint32_t Crc32c(std::string_view data);

// Checkpoints are little-endian: the host's byte order is written as is, and
// a big-endian host is refused at build time rather than writing files that
// no other machine reads.
static_assert(std::endian::native == std::endian::little,
              "qpole's binary files are little-endian; this host is not");

// Little-endian binary encoder for checkpoints. Arithmetic values, and
// arrays of them, are written as their bytes; a Pcg64::State is written field
// by field (see PutRngState), so that no padding byte reaches a file and two
// runs of one config and seed write identical checkpoints.
class BinaryWriter {
 public:
  template <typename T>
  void Put(const T& value) {
    if constexpr (std::is_same_v<T, Pcg64::State>) {
      PutRngState(value);
    } else {
      static_assert(std::is_trivially_copyable_v<T>);
      static_assert(std::is_arithmetic_v<T> || std::is_enum_v<T> ||
                        std::has_unique_object_representations_v<T>,
                    "a struct may hold padding: write its fields one by one");
      const char* p = reinterpret_cast<const char*>(&value);
      buffer_.append(p, sizeof(T));
    }
  }
  template <typename T>
  void PutVector(const std::vector<T>& values) {
    Put<uint64_t>(values.size());
    PutArray(values.data(), values.size());
  }
  // REQUIRES: T has no padding bytes (numbers, or structs of same-size
  // fields such as four 8-byte numbers).
  template <typename T>
  void PutArray(const T* data, size_t n) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (n == 0) return;  // data may be null
    buffer_.append(reinterpret_cast<const char*>(data), n * sizeof(T));
  }
  void PutString(std::string_view s) {
    Put<uint64_t>(s.size());
    buffer_.append(s.data(), s.size());
  }
  // 56 bytes at fixed offsets: state_hi, state_lo, inc_hi, inc_lo (u64 each),
  // has_uint32 (u8), 3 zero bytes, uinteger (u32), has_normal (u8), 7 zero
  // bytes, normal (f64). The layout of the struct on x86-64 and AArch64, with
  // its padding zeroed, so files written before keep loading.
  void PutRngState(const Pcg64::State& s);
  const std::string& buffer() const { return buffer_; }

 private:
  std::string buffer_;
};

// Decoder matching BinaryWriter. Every read is bounds-checked before anything
// is allocated or copied: running past the end throws Error("<what>:
// truncated"), a count larger than the bytes left throws Error("<what>:
// corrupt ..."), and a bool field that is neither 0 nor 1 is corrupt too.
class BinaryReader {
 public:
  BinaryReader(std::string_view data, std::string what)
      : data_(data), what_(std::move(what)) {}
  template <typename T>
  T Get() {
    if constexpr (std::is_same_v<T, Pcg64::State>) {
      return GetRngState();
    } else if constexpr (std::is_same_v<T, bool>) {
      const uint8_t b = Get<uint8_t>();
      if (b > 1) throw Error(what_ + ": corrupt (flag byte " + std::to_string(b) + ")");
      return b != 0;
    } else {
      static_assert(std::is_trivially_copyable_v<T>);
      T value;
      Need(sizeof(T));
      std::memcpy(&value, data_.data() + pos_, sizeof(T));
      pos_ += sizeof(T);
      return value;
    }
  }
  template <typename T>
  std::vector<T> GetVector(uint64_t max_elements = UINT64_MAX) {
    const uint64_t n = Get<uint64_t>();
    if (n > max_elements || n > remaining() / sizeof(T)) {
      throw Error(what_ + ": corrupt (vector length " + std::to_string(n) +
                  (n > max_elements
                       ? ", at most " + std::to_string(max_elements)
                       : ", " + std::to_string(remaining()) + " bytes left") +
                  ")");
    }
    std::vector<T> v(n);
    GetArray(v.data(), n);
    return v;
  }
  template <typename T>
  void GetArray(T* out, size_t n) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (n > remaining() / sizeof(T)) throw Error(what_ + ": truncated");
    if (n == 0) return;  // out may be null
    std::memcpy(out, data_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  std::string GetString(uint64_t max_length = UINT64_MAX) {
    const uint64_t n = Get<uint64_t>();
    if (n > max_length || n > remaining()) {
      throw Error(what_ + ": corrupt (string length " + std::to_string(n) + ")");
    }
    std::string s(data_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  Pcg64::State GetRngState();
  bool AtEnd() const { return pos_ == data_.size(); }
  size_t remaining() const { return data_.size() - pos_; }
  const std::string& what() const { return what_; }

 private:
  void Need(size_t n) {
    if (remaining() < n) throw Error(what_ + ": truncated");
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
// naming the path when it is missing, truncated, fails its checksum (checked
// before the kind and version, so that damage is called damage), or is a
// sound file of another kind or version.
std::string ReadChecksummedFile(const std::filesystem::path& path,
                                std::string_view magic8, uint32_t version);

namespace internal {
// The fsync WriteFileAtomic calls; tests replace it to inject failures.
extern int (*fsync_for_io)(int fd);
}  // namespace internal

}  // namespace qpole

#endif  // QPOLE_CORE_IO_H_
