#include "core/io.h"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace qpole {
namespace fs = std::filesystem;

namespace {
std::string ErrnoText() { return std::strerror(errno); }

std::atomic<uint64_t> temp_counter{0};
}  // namespace

void WriteFileAtomic(const fs::path& path, std::string_view contents) {
  fs::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  std::string tmp = (dir / ("." + path.filename().string() + ".tmp." +
                            std::to_string(::getpid()) + "." +
                            std::to_string(temp_counter++)))
                        .string();
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw Error("cannot write '" + path.string() + "': " + ErrnoText());
  }
  size_t done = 0;
  while (done < contents.size()) {
    ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      std::string why = ErrnoText();
      ::close(fd);
      ::unlink(tmp.c_str());
      throw Error("cannot write '" + path.string() + "': " + why);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    std::string why = ErrnoText();
    ::unlink(tmp.c_str());
    throw Error("cannot write '" + path.string() + "': " + why);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::string why = ErrnoText();
    ::unlink(tmp.c_str());
    throw Error("cannot write '" + path.string() + "': " + why);
  }
}

std::string ReadFile(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw Error("cannot read '" + path.string() + "': is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read '" + path.string() + "': " + ErrnoText());
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error("cannot read '" + path.string() + "'");
  return ss.str();
}

void EnsureWritableDirectory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    throw Error("cannot create output directory '" + dir.string() +
                "': " + ec.message());
  }
  if (!fs::is_directory(dir)) {
    throw Error("output path '" + dir.string() + "' is not a directory");
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw Error("output directory '" + dir.string() +
                "' is not writable: " + ErrnoText());
  }
}

namespace {
std::array<uint32_t, 256> MakeCrcTable() {
  std::array<uint32_t, 256> t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
    t[i] = c;
  }
  return t;
}
}  // namespace

uint32_t Crc32c(std::string_view data) {
  static const std::array<uint32_t, 256> table = MakeCrcTable();
  uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char b : data) crc = table[(crc ^ b) & 0xFF] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

void WriteChecksummedFile(const fs::path& path, std::string_view magic8,
                          uint32_t version, std::string_view payload) {
  QPOLE_CHECK_EQ(magic8.size(), size_t{8});
  BinaryWriter w;
  w.PutArray(magic8.data(), 8);
  w.Put<uint32_t>(version);
  w.Put<uint64_t>(payload.size());
  w.PutArray(payload.data(), payload.size());
  w.Put<uint32_t>(Crc32c(w.buffer()));
  WriteFileAtomic(path, w.buffer());
}

std::string ReadChecksummedFile(const fs::path& path, std::string_view magic8,
                                uint32_t version) {
  std::string data = ReadFile(path);
  const std::string what = "checkpoint '" + path.string() + "'";
  constexpr size_t kHeader = 8 + 4 + 8;
  if (data.size() < kHeader + 4) throw Error(what + ": truncated");
  if (std::string_view(data).substr(0, 8) != magic8) {
    throw Error(what + ": not a qpole file of the expected kind");
  }
  BinaryReader r(std::string_view(data).substr(8), what);
  uint32_t got_version = r.Get<uint32_t>();
  if (got_version != version) {
    throw Error(what + ": format version " + std::to_string(got_version) +
                ", this build reads version " + std::to_string(version));
  }
  uint64_t n = r.Get<uint64_t>();
  if (n != data.size() - kHeader - 4) {
    throw Error(what + ": truncated or corrupt (length mismatch)");
  }
  uint32_t stored;
  std::memcpy(&stored, data.data() + kHeader + n, 4);
  if (stored != Crc32c(std::string_view(data).substr(0, kHeader + n))) {
    throw Error(what + ": corrupt (checksum mismatch)");
  }
  return data.substr(kHeader, n);
}

}  // namespace qpole
