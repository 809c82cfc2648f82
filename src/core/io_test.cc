// Atomic writes and checksummed files: round trips, and every kind of damage
// (truncation, any flipped byte, wrong magic, wrong version) is rejected with
// a message naming the file.
#include "core/io.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <new>
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error_testing.h"

namespace qpole {
namespace {

namespace fs = std::filesystem;

class IoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("qpole_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<std::string> Entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) {
      names.push_back(e.path().filename().string());
    }
    return names;
  }

  // Expects ReadChecksummedFile to throw an Error naming the file and `needle`.
  void ExpectRejected(const fs::path& p, const std::string& needle,
                      std::string_view magic = "QPOLETST",
                      uint32_t version = 3) {
    const std::string msg = ErrorOf([&] { ReadChecksummedFile(p, magic, version); });
    EXPECT_FALSE(msg.empty()) << "accepted a damaged file, expected '" << needle << "'";
    EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  }

  fs::path dir_;
};

TEST_F(IoTest, AtomicWriteLeavesOnlyTheTarget) {
  const fs::path p = dir_ / "out.txt";
  WriteFileAtomic(p, "first");
  WriteFileAtomic(p, "second, longer contents");
  EXPECT_EQ(ReadFile(p), "second, longer contents");
  EXPECT_EQ(Entries(), std::vector<std::string>{"out.txt"});
}

TEST_F(IoTest, AtomicWriteFailureLeavesNothingAndNamesThePath) {
  const fs::path p = dir_ / "missing_dir" / "out.txt";
  const std::string msg = ErrorOf([&] { WriteFileAtomic(p, "x"); });
  EXPECT_FALSE(msg.empty()) << "wrote into a missing directory";
  EXPECT_NE(msg.find(p.string()), std::string::npos);
  EXPECT_TRUE(Entries().empty());
}

TEST_F(IoTest, ReadFileErrorsNameThePath) {
  EXPECT_THROW(ReadFile(dir_ / "nope"), Error);
  const std::string msg = ErrorOf([&] { ReadFile(dir_); });
  EXPECT_FALSE(msg.empty());
  EXPECT_NE(msg.find("directory"), std::string::npos);
}

TEST(Crc32cTest, KnownValues) {
  // Check value of CRC-32C (RFC 3720, B.4), and the empty string.
  EXPECT_EQ(Crc32c("123456789"), 0xE3069283u);
  EXPECT_EQ(Crc32c(""), 0u);
  EXPECT_EQ(Crc32c(std::string(32, '\0')), 0x8A9136AAu);
}

TEST_F(IoTest, ChecksummedRoundTrip) {
  const fs::path p = dir_ / "ckpt.bin";
  BinaryWriter w;
  w.Put<uint32_t>(0xDEADBEEF);
  w.Put<double>(-0.0);
  w.PutVector(std::vector<float>{1.5f, -2.25f, 3.0f});
  w.PutString("hello\0world");
  const std::string payload = w.buffer() + std::string("\0\xff", 2);
  WriteChecksummedFile(p, "QPOLETST", 3, payload);
  EXPECT_EQ(Entries(), std::vector<std::string>{"ckpt.bin"});
  const std::string got = ReadChecksummedFile(p, "QPOLETST", 3);
  ASSERT_EQ(got, payload);

  BinaryReader r(got, "payload");
  EXPECT_EQ(r.Get<uint32_t>(), 0xDEADBEEFu);
  const double z = r.Get<double>();
  EXPECT_TRUE(z == 0.0 && std::signbit(z));
  EXPECT_EQ(r.GetVector<float>(), (std::vector<float>{1.5f, -2.25f, 3.0f}));
  EXPECT_EQ(r.GetString(), "hello");
  EXPECT_EQ(r.Get<char>(), '\0');
  EXPECT_EQ(static_cast<unsigned char>(r.Get<char>()), 0xffu);
  EXPECT_TRUE(r.AtEnd());
  EXPECT_THROW(r.Get<char>(), Error);
}

TEST_F(IoTest, EmptyPayloadRoundTrips) {
  const fs::path p = dir_ / "empty.bin";
  WriteChecksummedFile(p, "QPOLETST", 3, "");
  EXPECT_EQ(ReadChecksummedFile(p, "QPOLETST", 3), "");
}

TEST_F(IoTest, TruncatedFileDetected) {
  const fs::path p = dir_ / "ckpt.bin";
  WriteChecksummedFile(p, "QPOLETST", 3, std::string(100, 'q'));
  const std::string full = ReadFile(p);
  for (size_t keep :
       {full.size() - 1, full.size() - 4, size_t{30}, size_t{10}, size_t{0}}) {
    WriteFileAtomic(p, full.substr(0, keep));
    ExpectRejected(p, "truncated");
  }
}

TEST_F(IoTest, EveryFlippedByteDetected) {
  const fs::path p = dir_ / "ckpt.bin";
  WriteChecksummedFile(p, "QPOLETST", 3, "some payload bytes 0123456789");
  const std::string good = ReadFile(p);
  for (size_t i = 0; i < good.size(); ++i) {
    std::string bad = good;
    bad[i] ^= 0x10;
    WriteFileAtomic(p, bad);
    EXPECT_THROW(ReadChecksummedFile(p, "QPOLETST", 3), Error) << "byte " << i;
  }
  // A flipped payload byte is reported as a checksum failure.
  std::string bad = good;
  bad[8 + 4 + 8 + 3] ^= 0x01;
  WriteFileAtomic(p, bad);
  ExpectRejected(p, "checksum mismatch");
}

TEST_F(IoTest, WrongMagicAndVersionRejected) {
  const fs::path p = dir_ / "ckpt.bin";
  WriteChecksummedFile(p, "QPOLETST", 3, "payload");
  ExpectRejected(p, "not a qpole file of the expected kind", "QPOLEOTH", 3);
  ExpectRejected(p, "format version 3", "QPOLETST", 4);
  EXPECT_EQ(ReadChecksummedFile(p, "QPOLETST", 3), "payload");
  WriteFileAtomic(p, "name,value\n1,2\n");
  ExpectRejected(p, "not a qpole file of the expected kind");
}

// Damage to the version or magic bytes is damage: the checksum is checked
// before the kind and version are read.
TEST_F(IoTest, CorruptedVersionOrMagicByteIsAChecksumError) {
  const fs::path p = dir_ / "ckpt.bin";
  WriteChecksummedFile(p, "QPOLETST", 3, "payload");
  const std::string good = ReadFile(p);
  for (size_t i : {size_t{5}, size_t{7}, size_t{8}, size_t{11}}) {
    std::string bad = good;
    bad[i] ^= 0x04;
    WriteFileAtomic(p, bad);
    ExpectRejected(p, "checksum mismatch");
  }
}

// Pcg64::State has 10 padding bytes. They must not reach the file: the state
// is written field by field at fixed offsets, padding as zeros.
TEST(BinaryWriterTest, RngStateWrittenWithoutMemoryContents) {
  alignas(Pcg64::State) unsigned char raw[sizeof(Pcg64::State)];
  std::memset(raw, 0xAB, sizeof(raw));
  auto* st = new (raw) Pcg64::State;
  Pcg64 rng(42);
  rng.NextFloat();  // leaves a buffered 32-bit half
  rng.Normal();     // and a cached normal
  *st = rng.GetState();
  std::memset(raw + 33, 0xAB, 3);  // whatever the assignment did to padding
  std::memset(raw + 41, 0xAB, 7);
  BinaryWriter w;
  w.Put(*st);
  const std::string& b = w.buffer();
  ASSERT_EQ(b.size(), 56u);
  for (size_t i : {33, 34, 35, 41, 42, 43, 44, 45, 46, 47}) {
    EXPECT_EQ(b[i], '\0') << "padding byte " << i;
  }
  EXPECT_EQ(b[32], '\1');
  EXPECT_EQ(b[40], '\1');
  BinaryReader r(b, "rng");
  const Pcg64::State back = r.Get<Pcg64::State>();
  EXPECT_TRUE(r.AtEnd());
  EXPECT_EQ(back, rng.GetState());
  Pcg64 copy(0);
  copy.SetState(back);
  EXPECT_EQ(copy.NextUint64(), rng.NextUint64());

  // A flag byte that is neither 0 nor 1 is corrupt, not undefined behaviour.
  std::string bad = b;
  bad[32] = 7;
  BinaryReader rb(bad, "rng");
  const std::string msg = ErrorOf([&] { rb.Get<Pcg64::State>(); });
  EXPECT_FALSE(msg.empty());
  EXPECT_NE(msg.find("rng: corrupt (flag byte 7)"), std::string::npos) << msg;
}

TEST(BinaryWriterTest, LittleEndianOnDisk) {
  BinaryWriter w;
  w.Put<uint32_t>(0x01020304u);
  EXPECT_EQ(w.buffer(), std::string("\x04\x03\x02\x01", 4));
}

// Counts without allocating or overflowing: a huge array count is truncation,
// a huge string length corruption, and empty arrays may be null.
TEST(BinaryReaderTest, HugeCountsRejectedBeforeAllocating) {
  BinaryWriter w;
  w.Put<uint64_t>(UINT64_MAX / 2);
  w.Put<double>(1.0);
  {
    BinaryReader r(w.buffer(), "blob");
    EXPECT_THROW(r.GetString(), Error);
  }
  {
    BinaryReader r(w.buffer(), "blob");
    std::vector<double> out(1);
    // n * sizeof(double) wraps around to a small number without the check.
    EXPECT_THROW(r.GetArray(out.data(), (SIZE_MAX / 8) + 2), Error);
  }
  {
    BinaryReader r(w.buffer(), "blob");
    const std::string msg = ErrorOf([&] { r.GetVector<double>(4); });
    EXPECT_FALSE(msg.empty());
    EXPECT_NE(msg.find("blob: corrupt"), std::string::npos);
  }
  BinaryWriter e;
  e.PutArray<float>(nullptr, 0);
  BinaryReader r(e.buffer(), "empty");
  r.GetArray<float>(nullptr, 0);
  EXPECT_TRUE(r.AtEnd());
}

int OpenDescriptors() {
  int n = 0;
  for (const auto& e : fs::directory_iterator("/proc/self/fd")) {
    (void)e;
    ++n;
  }
  return n;
}

int failing_fsync(int) {
  errno = EIO;
  return -1;
}

std::vector<bool> fsynced_directories;
int recording_fsync(int fd) {
  struct stat st;
  fsynced_directories.push_back(::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode));
  return ::fsync(fd);
}

// A failed fsync closes the descriptor, removes the temporary file and names
// the path.
TEST_F(IoTest, AtomicWriteFsyncFailureLeaksNothing) {
  const fs::path p = dir_ / "out.txt";
  auto* saved = internal::fsync_for_io;
  internal::fsync_for_io = failing_fsync;
  const int before = OpenDescriptors();
  for (int i = 0; i < 20; ++i) {
    const std::string msg = ErrorOf([&] { WriteFileAtomic(p, "contents"); });
    EXPECT_FALSE(msg.empty()) << "fsync failure ignored";
    EXPECT_NE(msg.find(p.string()), std::string::npos);
  }
  internal::fsync_for_io = saved;
  EXPECT_EQ(OpenDescriptors(), before);
  EXPECT_TRUE(Entries().empty());
}

// The file is fsynced, then (after the rename) its directory.
TEST_F(IoTest, AtomicWriteSyncsFileThenDirectory) {
  auto* saved = internal::fsync_for_io;
  internal::fsync_for_io = recording_fsync;
  fsynced_directories.clear();
  WriteFileAtomic(dir_ / "out.txt", "x");
  internal::fsync_for_io = saved;
  EXPECT_EQ(fsynced_directories, (std::vector<bool>{false, true}));
}

// Temporary files of a crashed writer on this host are removed by the next
// write of the same file; those of a live process, or of another file, stay.
TEST_F(IoTest, AtomicWriteRemovesTempFilesOfDeadProcesses) {
  char host[256] = {};
  ASSERT_EQ(::gethostname(host, sizeof(host) - 1), 0);
  std::string h(host);
  for (char& c : h) {
    if (c == '/' || c == '.') c = '_';
  }
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);  // a pid that is gone
  const std::string dead = ".out.txt.tmp." + h + "." + std::to_string(child) + ".0";
  const std::string live = ".out.txt.tmp." + h + ".1.0";  // init runs
  const std::string other_file = ".other.txt.tmp." + h + "." + std::to_string(child) + ".0";
  const std::string other_host = ".out.txt.tmp.elsewhere." + std::to_string(child) + ".0";
  for (const std::string& f : {dead, live, other_file, other_host}) {
    WriteFileAtomic(dir_ / f, "left by a crash");
  }
  WriteFileAtomic(dir_ / "out.txt", "new");
  std::vector<std::string> got = Entries();
  std::sort(got.begin(), got.end());
  std::vector<std::string> want = {live, other_file, other_host, "out.txt"};
  std::sort(want.begin(), want.end());
  EXPECT_EQ(got, want);
}

TEST_F(IoTest, MissingCheckpointNamesThePath) {
  const fs::path p = dir_ / "absent.bin";
  const std::string msg = ErrorOf([&] { ReadChecksummedFile(p, "QPOLETST", 3); });
  EXPECT_FALSE(msg.empty());
  EXPECT_NE(msg.find(p.string()), std::string::npos);
}

TEST(BinaryReaderTest, CorruptVectorLengthRejected) {
  BinaryWriter w;
  w.Put<uint64_t>(uint64_t{1} << 60);  // claims 2^60 doubles
  w.Put<double>(1.0);
  BinaryReader r(w.buffer(), "blob");
  const std::string msg = ErrorOf([&] { r.GetVector<double>(); });
  EXPECT_FALSE(msg.empty());
  EXPECT_NE(msg.find("blob: corrupt"), std::string::npos);
}

// An empty vector's data() may be null, and memcpy with a null pointer is
// undefined even for zero bytes: UBSan (scripts/sanitize.sh) reports it. An
// empty evaluation log on resume took this path.
TEST(BinaryReaderTest, EmptyVectorsRoundTrip) {
  BinaryWriter w;
  w.PutVector(std::vector<double>{});
  w.PutArray(static_cast<const float*>(nullptr), 0);
  w.Put<uint32_t>(7);
  BinaryReader r(w.buffer(), "blob");
  EXPECT_TRUE(r.GetVector<double>().empty());
  std::vector<float> none;
  r.GetArray(none.data(), 0);
  EXPECT_EQ(r.Get<uint32_t>(), 7u);
  EXPECT_TRUE(r.AtEnd());
}

}  // namespace
}  // namespace qpole
