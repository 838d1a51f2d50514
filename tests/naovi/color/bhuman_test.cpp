#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "naovi/color/lut.h"
#include "test_util.h"

using namespace naovi;
using namespace naovi::color;
using ::testing::HasSubstr;

namespace {
void run(std::vector<std::uint8_t>& b, std::uint32_t len, std::uint8_t cls) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(len >> (8 * i)));
  b.push_back(cls);
}
std::string colTableErrorOf(const std::vector<std::uint8_t>& b) {
  try {
    parseBHumanColTable(b, "ct.c64");
  } catch (const LutError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(BHumanColTable, RunsOverwriteTheirLastEntryAndClassesMap) {
  std::vector<std::uint8_t> b;
  run(b, 10, 5);  // green: writes 0..10, cell 10 is overwritten by the next run
  run(b, 5, 1);   // orange: 10..15
  run(b, static_cast<std::uint32_t>(CubeLut::kCells - 15), 6);  // black -> none, to the end
  b.insert(b.end(), {0, 0, 0, 0});                              // the file's closing zero length
  const CubeLut c = parseBHumanColTable(b, "ct.c64");
  EXPECT_EQ(c.cells()[0], 1);  // green is class 1 here
  EXPECT_EQ(c.cells()[9], 1);
  EXPECT_EQ(c.cells()[10], 3);  // orange
  EXPECT_EQ(c.cells()[14], 3);
  EXPECT_EQ(c.cells()[15], 0);  // black: no class
  EXPECT_EQ(c.cells().back(), 0);
}

TEST(BHumanColTable, MapsAllNineClasses) {
  std::vector<std::uint8_t> b;
  for (std::uint8_t k = 0; k <= 8; ++k) run(b, 1, k);
  run(b, static_cast<std::uint32_t>(CubeLut::kCells - 9), 0);
  const CubeLut c = parseBHumanColTable(b, "ct.c64");
  const char* want[9] = {"", "orange", "yellow", "blue", "white", "green", "", "red", "robotblue"};
  for (int k = 0; k <= 8; ++k) {
    const int idx = c.cells()[k];
    EXPECT_EQ(idx ? c.classes()[idx - 1].name : std::string(), want[k]) << k;
  }
}

TEST(BHumanColTable, BadInputNamesTheByteOffset) {
  std::vector<std::uint8_t> b;
  run(b, 100, 5);
  EXPECT_THAT(colTableErrorOf(b), HasSubstr("ct.c64: byte offset 5: the runs cover 100 cells"));
  b.push_back(1);
  EXPECT_THAT(colTableErrorOf(b), HasSubstr("byte offset 5: truncated run"));
  std::vector<std::uint8_t> c;
  run(c, 1, 9);
  EXPECT_THAT(colTableErrorOf(c), HasSubstr("byte offset 4: unknown class 9"));
  std::vector<std::uint8_t> d;
  run(d, static_cast<std::uint32_t>(CubeLut::kCells + 1), 5);
  EXPECT_THAT(colTableErrorOf(d), HasSubstr("byte offset 0: run of 262145"));
  EXPECT_THAT(colTableErrorOf({}), HasSubstr("the runs cover 0 cells"));
  EXPECT_THROW(importBHumanColTable("/nonexistent.c64"), LutError);
}

// The README's figures for image 0 with B-Human's table: about 62 % green, 32 % white, 1.1 % blue,
// 0.4 % orange.
TEST(BHumanColTable, Image0ClassifiesAsTheDataReadmeSays) {
  const CubeLut c = importBHumanColTable(colortest::bhumanColTable());
  const auto frames = colortest::bhumanFrames();
  ASSERT_EQ(frames.size(), 160u) << "B-Human 2009 frames missing under " << colortest::dataDir();
  const ClassImage ci = c.classify(frames[0].view());
  long n[8] = {0};
  for (auto k : ci.data) ++n[k];
  const double total = static_cast<double>(ci.data.size());
  EXPECT_NEAR(n[c.findClass("green")] / total, 0.62, 0.01);
  EXPECT_NEAR(n[c.findClass("white")] / total, 0.32, 0.01);
  EXPECT_NEAR(n[c.findClass("blue")] / total, 0.011, 0.002);
  EXPECT_NEAR(n[c.findClass("orange")] / total, 0.004, 0.001);
}

TEST(FitBitLut, OneBoxPerClassFromACube) {
  CubeLut cube;
  // Class 1: the box of cells y 2..5, u 10..12, v 20..29, with one hole; class 3 a single cell.
  for (int y = 2; y <= 5; ++y)
    for (int u = 10; u <= 12; ++u)
      for (int v = 20; v <= 29; ++v) cube.set(y, u, v, 1);
  cube.set(3, 11, 25, 0);
  cube.set(40, 40, 40, 3);
  const BitLut b = fitBitLut(cube);
  EXPECT_EQ(b.classIndex(8, 40, 80), 1);    // cell (2,10,20)
  EXPECT_EQ(b.classIndex(23, 51, 119), 1);  // cell (5,12,29), the far corner
  EXPECT_EQ(b.classIndex(24, 51, 119), 0);
  EXPECT_EQ(b.classIndex(13, 45, 101), 1);  // the hole: a box cannot leave it out
  EXPECT_EQ(b.classIndex(160, 160, 160), 3);
  EXPECT_EQ(b.classIndex(0, 0, 0), 0);
  EXPECT_EQ(b.classIndex(100, 100, 100), 0);
  // A class whose cells weigh nothing gets no box; a negative penalty is not needed to see it.
  FitOptions o;
  o.weights.assign(CubeLut::kCells, 1.0);
  o.weights[CubeLut::cellOf(160, 160, 160)] = 0;
  EXPECT_EQ(fitBitLut(cube, o).classIndex(160, 160, 160), 0);
  o.weights.resize(5);
  EXPECT_THROW(fitBitLut(cube, o), std::invalid_argument);
}
