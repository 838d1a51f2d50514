// Damaged logs: a cut at every byte of the last chunk, flipped bytes anywhere, bad headers.
#include <gtest/gtest.h>

#include <cstring>

#include "log_test_util.h"
#include "naokit/log/bytes.h"

using namespace naokit::log;

namespace {
// A log of `chunks` chunks, each holding `perChunk` sonar records (a flush after each group), and the
// byte offset where each chunk starts.
struct Fixture {
  std::vector<std::uint8_t> bytes;
  std::vector<std::uint64_t> chunkStart;
  int perChunk = 0;
};

Fixture makeLog(const std::string& tag, int chunks, int perChunk) {
  Fixture fx;
  fx.perChunk = perChunk;
  const std::string path = logtest::tempPath(tag);
  {
    WriterOptions opt;
    opt.background = false;
    opt.fsync = FsyncPolicy::Never;
    opt.chunkBytes = 1u << 20;
    LogWriter w(path, opt);
    auto s = w.addStream(StreamType::Sonar, "sonar");
    auto v = w.addStream(StreamType::Value, "key");
    for (int c = 0; c < chunks; ++c) {
      for (int i = 0; i < perChunk; ++i) {
        const int k = c * perChunk + i;
        if (i % 2) {
          w.write(s, k, SonarRecord{static_cast<float>(k), 1.0f});
        } else {
          w.write(v, k, naokit::Value(k));
        }
      }
      w.flush();
    }
  }
  fx.bytes = logtest::readAll(path);
  std::remove(path.c_str());
  std::uint64_t off = kFileHeaderSize;
  while (off < fx.bytes.size()) {
    fx.chunkStart.push_back(off);
    off += kChunkHeaderSize + loadU32(&fx.bytes[off + 8]);
  }
  EXPECT_EQ(off, fx.bytes.size());
  EXPECT_EQ(fx.chunkStart.size(), static_cast<std::size_t>(chunks));
  return fx;
}

// The timestamps (= record numbers) the reader delivers.
std::vector<std::int64_t> delivered(const LogReader& r) {
  std::vector<std::int64_t> t;
  for (const Record& rec : r.records()) t.push_back(rec.timestamp_us);
  return t;
}
}  // namespace

TEST(LogDamage, CutAtEveryByteOfTheLastChunkRecoversAllEarlierChunks) {
  const Fixture fx = makeLog("cut", 4, 10);
  const std::uint64_t last = fx.chunkStart.back();
  std::vector<std::int64_t> earlier;
  for (int k = 0; k < 3 * fx.perChunk; ++k) earlier.push_back(k);
  for (std::uint64_t cut = last; cut < fx.bytes.size(); ++cut) {
    LogReader r =
        LogReader::fromBytes(std::vector<std::uint8_t>(fx.bytes.begin(), fx.bytes.begin() + cut), "cut.nklog");
    ASSERT_EQ(delivered(r), earlier) << "cut at " << cut;
    EXPECT_EQ(r.chunkCount(), 3u);
    if (cut == last) {
      EXPECT_TRUE(r.damage().empty());  // a clean cut between chunks is a shorter log, not damage
    } else {
      ASSERT_EQ(r.damage().size(), 1u) << "cut at " << cut;
      EXPECT_EQ(r.damage()[0].offset, last);
      EXPECT_EQ(r.damage()[0].skipped, cut - last);
      EXPECT_NE(r.damage()[0].message.find("cut.nklog: byte " + std::to_string(last)), std::string::npos)
          << r.damage()[0].message;
    }
  }
  // Uncut: all four chunks.
  LogReader whole = LogReader::fromBytes(fx.bytes);
  EXPECT_EQ(whole.records().size(), 40u);
  EXPECT_TRUE(whole.damage().empty());
}

TEST(LogDamage, EveryCorruptByteInAMiddleChunkIsDetectedAndTheOtherChunksRecovered) {
  const Fixture fx = makeLog("flip", 3, 6);
  const std::uint64_t begin = fx.chunkStart[1], end = fx.chunkStart[2];
  std::vector<std::int64_t> others;
  for (int k = 0; k < 6; ++k) others.push_back(k);
  for (int k = 12; k < 18; ++k) others.push_back(k);
  for (std::uint64_t at = begin; at < end; ++at) {
    std::vector<std::uint8_t> b = fx.bytes;
    b[at] ^= 0x5A;
    LogReader r = LogReader::fromBytes(std::move(b), "flip.nklog");
    ASSERT_EQ(delivered(r), others) << "byte " << at;
    ASSERT_EQ(r.damage().size(), 1u) << "byte " << at;
    EXPECT_EQ(r.damage()[0].offset, begin);
    EXPECT_EQ(r.damage()[0].skipped, end - begin);
  }
}

TEST(LogDamage, GarbageBetweenChunksIsSkippedAndReported) {
  const Fixture fx = makeLog("junk", 2, 4);
  std::vector<std::uint8_t> b(fx.bytes.begin(), fx.bytes.begin() + static_cast<long>(fx.chunkStart[1]));
  const std::vector<std::uint8_t> junk = {'N', 'K', 'C', 'H', 1, 2, 3, 'N', 'K', 9, 9};
  b.insert(b.end(), junk.begin(), junk.end());
  b.insert(b.end(), fx.bytes.begin() + static_cast<long>(fx.chunkStart[1]), fx.bytes.end());
  LogReader r = LogReader::fromBytes(std::move(b));
  EXPECT_EQ(r.records().size(), 8u);
  ASSERT_EQ(r.damage().size(), 1u);
  EXPECT_EQ(r.damage()[0].offset, fx.chunkStart[1]);
  EXPECT_EQ(r.damage()[0].skipped, junk.size());
}

TEST(LogDamage, StreamsDeclaredInALostChunkAreStillKnownLater) {
  // Every chunk repeats the stream definitions: losing the first chunk keeps the streams.
  const Fixture fx = makeLog("defs", 3, 4);
  std::vector<std::uint8_t> b = fx.bytes;
  b[fx.chunkStart[0] + kChunkHeaderSize + 3] ^= 1;
  LogReader r = LogReader::fromBytes(std::move(b));
  EXPECT_EQ(r.records().size(), 8u);
  ASSERT_NE(r.findStream("sonar"), nullptr);
  EXPECT_EQ(r.findStream("sonar")->count, 4u);
}

TEST(LogDamage, NotALogIsAnErrorNamingTheFile) {
  auto expectError = [](std::vector<std::uint8_t> b, const std::string& part) {
    try {
      LogReader::fromBytes(std::move(b), "x.bin");
      ADD_FAILURE() << "no error";
    } catch (const LogError& e) {
      EXPECT_NE(std::string(e.what()).find("x.bin"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expectError({}, "shorter than the 16-byte header");
  expectError(std::vector<std::uint8_t>(40, 'A'), "bad magic");
  Fixture fx = makeLog("hdr", 1, 1);
  std::vector<std::uint8_t> b = fx.bytes;
  b[8] = 2;  // version
  expectError(b, "checksum");
  EXPECT_THROW(LogReader::open("/nonexistent/log.nklog"), LogError);
}
