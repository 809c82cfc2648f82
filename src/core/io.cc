#include "core/io.h"

#include <fcntl.h>
#include <signal.h>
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

std::string HostName() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof(buf) - 1) != 0 || buf[0] == '\0') return "host";
  std::string h(buf);
  for (char& c : h) {
    if (c == '/' || c == '.') c = '_';  // one path component, split on '.'
  }
  return h;
}

const std::string& ThisHost() {
  static const std::string host = HostName();
  return host;
}

// Removes ".NAME.tmp.HOST.PID.N" files in `dir` written by a process of this
// host that is gone. Best effort: a file that cannot be removed stays.
void RemoveStaleTemps(const fs::path& dir, const std::string& name) {
  const std::string prefix = "." + name + ".tmp." + ThisHost() + ".";
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string f = it->path().filename().string();
    if (f.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = f.substr(prefix.size());  // PID.N
    const size_t dot = rest.find('.');
    if (dot == std::string::npos || dot == 0) continue;
    long long pid = 0;
    bool digits = true;
    for (size_t i = 0; i < dot; ++i) {
      if (rest[i] < '0' || rest[i] > '9' || pid > (1LL << 40)) {
        digits = false;
        break;
      }
      pid = pid * 10 + (rest[i] - '0');
    }
    if (!digits || pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code rm;
      fs::remove(it->path(), rm);
    }
  }
}

int FsyncDirectory(const fs::path& dir) {
  int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return -1;
  const int rc = internal::fsync_for_io(fd);
  const int saved = errno;
  ::close(fd);
  errno = saved;
  return rc;
}
}  // namespace

namespace internal {
int (*fsync_for_io)(int fd) = ::fsync;
}  // namespace internal

void WriteFileAtomic(const fs::path& path, std::string_view contents) {
  fs::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  const std::string name = path.filename().string();
  RemoveStaleTemps(dir, name);
  std::string tmp =
      (dir / ("." + name + ".tmp." + ThisHost() + "." +
              std::to_string(::getpid()) + "." + std::to_string(temp_counter++)))
          .string();
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw Error("cannot write '" + path.string() + "': " + ErrnoText());
  }
  auto fail = [&](const std::string& why) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    throw Error("cannot write '" + path.string() + "': " + why);
  };
  size_t done = 0;
  while (done < contents.size()) {
    ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(ErrnoText());
    }
    done += static_cast<size_t>(n);
  }
  if (internal::fsync_for_io(fd) != 0) fail(ErrnoText());
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0) fail(ErrnoText());
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail(ErrnoText());
  // The rename is durable only once the directory entry is on disk.
  if (FsyncDirectory(dir) != 0) {
    throw Error("cannot write '" + path.string() + "': syncing its directory: " +
                ErrnoText());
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
  const std::string_view bytes(data);
  // Not a qpole file at all (its magic does not start like `magic8`, "QPOLE"):
  // say so rather than "corrupt".
  const std::string_view family = magic8.substr(0, 5);
  const std::string_view head = bytes.substr(0, family.size());
  if (head != family.substr(0, head.size())) {
    throw Error(what + ": not a qpole file of the expected kind");
  }
  if (data.size() < kHeader + 4) throw Error(what + ": truncated");
  // Damage first: a flipped magic or version byte is corruption, not a file
  // of another kind or version.
  uint64_t n;
  std::memcpy(&n, data.data() + 12, 8);
  if (n != data.size() - kHeader - 4) {
    throw Error(what + ": truncated or corrupt (length mismatch)");
  }
  uint32_t stored;
  std::memcpy(&stored, data.data() + kHeader + n, 4);
  if (stored != Crc32c(bytes.substr(0, kHeader + n))) {
    throw Error(what + ": corrupt (checksum mismatch)");
  }
  if (bytes.substr(0, 8) != magic8) {
    throw Error(what + ": not a qpole file of the expected kind (a '" +
                std::string(bytes.substr(0, 8)) + "' file, expected '" +
                std::string(magic8) + "')");
  }
  uint32_t got_version;
  std::memcpy(&got_version, data.data() + 8, 4);
  if (got_version != version) {
    throw Error(what + ": format version " + std::to_string(got_version) +
                ", this build reads version " + std::to_string(version));
  }
  return data.substr(kHeader, n);
}

void BinaryWriter::PutRngState(const Pcg64::State& s) {
  Put<uint64_t>(s.state_hi);
  Put<uint64_t>(s.state_lo);
  Put<uint64_t>(s.inc_hi);
  Put<uint64_t>(s.inc_lo);
  Put<uint8_t>(s.has_uint32 ? 1 : 0);
  buffer_.append(3, '\0');
  Put<uint32_t>(s.uinteger);
  Put<uint8_t>(s.has_normal ? 1 : 0);
  buffer_.append(7, '\0');
  Put<double>(s.normal);
}

Pcg64::State BinaryReader::GetRngState() {
  Need(56);
  Pcg64::State s;
  s.state_hi = Get<uint64_t>();
  s.state_lo = Get<uint64_t>();
  s.inc_hi = Get<uint64_t>();
  s.inc_lo = Get<uint64_t>();
  s.has_uint32 = Get<bool>();
  pos_ += 3;  // padding, ignored: files written before held memory contents
  s.uinteger = Get<uint32_t>();
  s.has_normal = Get<bool>();
  pos_ += 7;
  s.normal = Get<double>();
  return s;
}

}  // namespace qpole
