// Atomic writes and checksummed files: round trips, and every kind of damage
// (truncation, any flipped byte, wrong magic, wrong version) is rejected with
// a message naming the file.
#include "core/io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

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
    try {
      ReadChecksummedFile(p, magic, version);
      ADD_FAILURE() << "accepted a damaged file, expected '" << needle << "'";
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
      EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    }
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
  try {
    WriteFileAtomic(p, "x");
    ADD_FAILURE() << "wrote into a missing directory";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos);
  }
  EXPECT_TRUE(Entries().empty());
}

TEST_F(IoTest, ReadFileErrorsNameThePath) {
  EXPECT_THROW(ReadFile(dir_ / "nope"), Error);
  try {
    ReadFile(dir_);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("directory"), std::string::npos);
  }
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
}

TEST_F(IoTest, MissingCheckpointNamesThePath) {
  const fs::path p = dir_ / "absent.bin";
  try {
    ReadChecksummedFile(p, "QPOLETST", 3);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos);
  }
}

TEST(BinaryReaderTest, CorruptVectorLengthRejected) {
  BinaryWriter w;
  w.Put<uint64_t>(uint64_t{1} << 60);  // claims 2^60 doubles
  w.Put<double>(1.0);
  BinaryReader r(w.buffer(), "blob");
  try {
    r.GetVector<double>();
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("blob: corrupt"), std::string::npos);
  }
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
