#include <gtest/gtest.h>

#include <random>

#include "naovi/color/lut.h"

using namespace naovi;
using namespace naovi::color;

namespace {

BitLut twoBoxes() {
  BitLut lut;                                   // 2009 classes
  lut.setBox(1, 40, 120, 90, 125, 90, 125);     // green
  lut.setBox(3, 60, 200, 50, 110, 150, 220);    // orange
  lut.setBox(2, 150, 255, 110, 145, 110, 145);  // white, overlaps nothing above
  return lut;
}

std::vector<std::uint8_t> randomRow(int width, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> b(static_cast<std::size_t>(2 * width));
  for (auto& x : b) x = static_cast<std::uint8_t>(rng());
  return b;
}

}  // namespace

TEST(BitLut, DefaultClassesOf2009) {
  BitLut lut;
  ASSERT_EQ(lut.classCount(), 7);
  const char* names[] = {"green", "white", "orange", "yellow", "blue", "red", "robotblue"};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(lut.classes()[i].name, names[i]);
  EXPECT_EQ(lut.findClass("blue"), 5);
  EXPECT_EQ(lut.findClass("black"), 0);
  EXPECT_EQ(lut.classIndex(0, 0, 0), 0);  // empty tables classify nothing
}

TEST(BitLut, MaskIsTheAndOfTheThreeTables) {
  const BitLut lut = twoBoxes();
  EXPECT_EQ(lut.mask(80, 100, 100), 0x01);
  EXPECT_EQ(lut.classIndex(80, 100, 100), 1);
  EXPECT_EQ(lut.mask(39, 100, 100), 0);   // Y just outside the green box
  EXPECT_EQ(lut.mask(120, 125, 125), 1);  // corners are inside
  EXPECT_EQ(lut.mask(121, 125, 125), 0);
  EXPECT_EQ(lut.classIndex(100, 80, 180), 3);
  for (int y = 0; y < 256; y += 5)
    for (int u = 0; u < 256; u += 3)
      for (int v = 0; v < 256; v += 7) {
        const auto m = lut.mask(y, u, v);
        EXPECT_EQ(m, lut.table(0)[y] & lut.table(1)[u] & lut.table(2)[v]);
      }
  EXPECT_EQ(lut.bytes().size(), 768u);
  EXPECT_EQ(lut.bytes()[256 + 100], lut.table(1)[100]);
}

TEST(BitLut, MoreThanOneBitGoesToTheFirstClassInPriorityOrder) {
  BitLut byOrder;  // priority = class order: green (1) before orange (3)
  byOrder.setBox(1, 0, 255, 0, 255, 0, 255);
  byOrder.setBox(3, 0, 255, 0, 255, 0, 255);
  EXPECT_EQ(byOrder.mask(10, 10, 10), 0x05);
  EXPECT_EQ(byOrder.classIndex(10, 10, 10), 1);
  BitLut orangeFirst(defaultClasses2009(), {3, 1, 2, 4, 5, 6, 7});
  orangeFirst.setBox(1, 0, 255, 0, 255, 0, 255);
  orangeFirst.setBox(3, 0, 255, 0, 255, 0, 255);
  EXPECT_EQ(orangeFirst.classIndex(10, 10, 10), 3);
  EXPECT_EQ(orangeFirst.indexOfMask(0x01), 1);
  EXPECT_EQ(orangeFirst.indexOfMask(0x7f), 3);
  EXPECT_EQ(orangeFirst.indexOfMask(0), 0);
}

TEST(BitLut, BadClassListsThrow) {
  EXPECT_THROW(BitLut(std::vector<ColorClass>{}), LutError);
  EXPECT_THROW(BitLut(std::vector<ColorClass>(9, ColorClass{"x", {0, 0, 0}})), LutError);
  using Cs = std::vector<ColorClass>;
  EXPECT_THROW(BitLut(Cs{{"a", {}}, {"a", {}}}), LutError);
  EXPECT_THROW(BitLut(Cs{{"", {}}}), LutError);
  EXPECT_THROW(BitLut(Cs{{"a", {}}, {"b", {}}}, {1, 1}), LutError);
  EXPECT_THROW(BitLut(Cs{{"a", {}}, {"b", {}}}, {1}), LutError);
  BitLut lut;
  EXPECT_THROW(lut.setRange(8, 0, 0, 10), std::out_of_range);
  EXPECT_THROW(lut.setRange(1, 3, 0, 10), std::out_of_range);
}

TEST(BitLut, FastRowsEqualThePixelByPixelReference) {
  const BitLut lut = twoBoxes();
  for (PixelFormat f : {PixelFormat::YUYV, PixelFormat::UYVY})
    for (ClassOutput what : {ClassOutput::Index, ClassOutput::Mask})
      for (unsigned seed = 1; seed < 20; ++seed) {
        const int width = 2 * static_cast<int>(seed) + 2;
        const auto row = randomRow(width, seed);
        std::vector<std::uint8_t> fast(width), ref(width);
        lut.classifyRow(row.data(), width, f, fast.data(), what);
        lut.classifyRowReference(row.data(), width, f, ref.data(), what);
        EXPECT_EQ(fast, ref) << toString(f) << " seed " << seed;
      }
}

TEST(BitLut, PairAndWholeImageAgreeWithPixels) {
  BitLut lut = twoBoxes();
  // Structured rows that hit every class: y sweeps, u and v from a small set.
  Image img(64, 8);
  for (int r = 0; r < 8; ++r)
    for (int x = 0; x < 64; x += 2) {
      std::uint8_t* p = img.row(r) + 2 * x;
      p[0] = static_cast<std::uint8_t>(4 * x);
      p[1] = static_cast<std::uint8_t>(r % 2 ? 100 : 80);
      p[2] = static_cast<std::uint8_t>(4 * x + 2);
      p[3] = static_cast<std::uint8_t>(r % 2 ? 100 : 180);
    }
  std::vector<std::uint8_t> out(static_cast<std::size_t>(70) * 8, 0xee);  // stride 70
  lut.classify(img.view(), out.data(), 70);
  const ImageView v = img.view();
  int seen[8] = {0};
  for (int r = 0; r < 8; ++r)
    for (int x = 0; x < 64; ++x) {
      const auto want = lut.classIndex(v.y(x, r), v.cb(x, r), v.cr(x, r));
      ASSERT_EQ(out[r * 70 + x], want) << x << "," << r;
      ++seen[want];
    }
  EXPECT_GT(seen[1], 0);
  EXPECT_GT(seen[3], 0);
  EXPECT_EQ(out[69], 0xee);  // padding untouched
  std::uint8_t pair[2];
  lut.classifyPair(img.row(1) + 2 * 20, PixelFormat::YUYV, pair);
  EXPECT_EQ(pair[0], lut.classIndex(v.y(20, 1), v.cb(20, 1), v.cr(20, 1)));
  EXPECT_EQ(pair[1], lut.classIndex(v.y(21, 1), v.cb(21, 1), v.cr(21, 1)));
  const ClassImage masks = lut.classify(img.view(), ClassOutput::Mask);
  EXPECT_EQ(masks.at(20, 1), lut.mask(v.y(20, 1), v.cb(20, 1), v.cr(20, 1)));
  ImageView bad = img.view();
  bad.width = 63;
  EXPECT_THROW(lut.classify(bad), std::invalid_argument);
  EXPECT_THROW(lut.classify(img.view(), out.data(), 10), std::invalid_argument);
}

TEST(CubeLut, IndexedByTheTopSixBitsOfEachChannel) {
  CubeLut cube;
  EXPECT_EQ(CubeLut::cellOf(255, 255, 255), CubeLut::kCells - 1);
  EXPECT_EQ(CubeLut::cellOf(4, 8, 12), (1u << 12) | (2u << 6) | 3u);
  cube.set(10, 20, 30, 3);
  EXPECT_EQ(cube.classIndex(40, 80, 120), 3);
  EXPECT_EQ(cube.classIndex(43, 83, 123), 3);
  EXPECT_EQ(cube.classIndex(44, 83, 123), 0);
  EXPECT_EQ(cube.mask(43, 83, 123), 0x04);
  EXPECT_THROW(cube.set(0, 0, 0, 8), std::out_of_range);
  EXPECT_THROW(cube.setCells(std::vector<std::uint8_t>(10, 0)), LutError);
  EXPECT_THROW(cube.setCells(std::vector<std::uint8_t>(CubeLut::kCells, 9)), LutError);
}

TEST(CubeLut, RowsEqualPixels) {
  CubeLut cube;
  std::vector<std::uint8_t> cells(CubeLut::kCells);
  std::mt19937 rng(7);
  for (auto& c : cells) c = static_cast<std::uint8_t>(rng() % 8);
  cube.setCells(cells);
  for (PixelFormat f : {PixelFormat::YUYV, PixelFormat::UYVY})
    for (ClassOutput what : {ClassOutput::Index, ClassOutput::Mask}) {
      const auto row = randomRow(320, 99);
      std::vector<std::uint8_t> out(320);
      cube.classifyRow(row.data(), 320, f, out.data(), what);
      const bool yuyv = f == PixelFormat::YUYV;
      for (int x = 0; x < 320; ++x) {
        const std::uint8_t* mp = row.data() + 4 * (x / 2);
        const std::uint8_t y = row[2 * x + (yuyv ? 0 : 1)], u = mp[yuyv ? 1 : 0], v = mp[yuyv ? 3 : 2];
        ASSERT_EQ(out[x], what == ClassOutput::Index ? cube.classIndex(y, u, v) : cube.mask(y, u, v)) << x;
      }
    }
}

TEST(Classifier, BothKindsBehindOneInterface) {
  BitLut bits = twoBoxes();
  CubeLut cube;
  for (int yc = 10; yc < 30; ++yc)
    for (int uc = 22; uc < 31; ++uc)
      for (int vc = 22; vc < 31; ++vc) cube.set(yc, uc, vc, 1);
  const Classifier* cs[] = {&bits, &cube};
  for (const Classifier* c : cs) {
    EXPECT_EQ(c->classIndex(80, 100, 100), 1);
    EXPECT_EQ(c->mask(80, 100, 100), 1);
    EXPECT_EQ(c->classes()[0].name, "green");
  }
}
