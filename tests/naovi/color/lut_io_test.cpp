#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "naovi/color/lut.h"

using namespace naovi::color;
using ::testing::HasSubstr;

namespace {

std::string lutFileErrorOf(const std::string& text, const std::string& name = "t.lut") {
  try {
    parseLut(text, name);
  } catch (const LutError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kSmall =
    "naokit-lut 1 bits\n"
    "# a comment line\n"
    "class green #00a000   # trailing comment\n"
    "class ball #ff8000\n"
    "range green Y 40-120\n"
    "range green U 90-125\n"
    "range green V 90-100 105-125\n"
    "range ball Y 60-200\n"
    "range ball U 50-110\n"
    "range ball V 150\n";

}  // namespace

TEST(LutFile, ParsesClassesColoursAndRanges) {
  const auto lut = parseLut(kSmall, "small.lut");
  auto* b = dynamic_cast<BitLut*>(lut.get());
  ASSERT_NE(b, nullptr);
  ASSERT_EQ(b->classCount(), 2);
  EXPECT_EQ(b->classes()[1].name, "ball");
  EXPECT_EQ(b->classes()[1].display.r, 0xff);
  EXPECT_EQ(b->classes()[1].display.g, 0x80);
  EXPECT_EQ(b->classIndex(80, 100, 95), 1);
  EXPECT_EQ(b->classIndex(80, 100, 102), 0);  // the gap 101-104 in V
  EXPECT_EQ(b->classIndex(100, 80, 150), 2);
  EXPECT_EQ(b->classIndex(100, 80, 151), 0);
}

TEST(LutFile, BitsRoundTripIncludingPerValueBitsAndPriority) {
  BitLut lut(defaultClasses2009(), {3, 1, 2, 4, 5, 6, 7});
  std::mt19937 rng(3);
  for (int c = 0; c < 3; ++c)
    for (auto& x : lut.table(c)) x = static_cast<std::uint8_t>(rng() & 0x7f);  // many runs: "bits" lines
  lut.setBox(5, 10, 20, 30, 40, 50, 60);                                       // a box: "range" lines
  lut.tablesChanged();
  const std::string text = formatLut(lut, "two\nlines");
  EXPECT_THAT(text, HasSubstr("bits green Y "));
  EXPECT_THAT(text, HasSubstr("range blue Y 10-20"));
  EXPECT_THAT(text, HasSubstr("priority orange green"));
  const auto back = parseLut(text, "rt.lut");
  auto* b = dynamic_cast<BitLut*>(back.get());
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->bytes(), lut.bytes());
  EXPECT_EQ(b->priorityOrder(), lut.priorityOrder());
  EXPECT_EQ(formatLut(*b, "two\nlines"), text);
}

TEST(LutFile, CubeRoundTrip) {
  CubeLut cube;
  std::vector<std::uint8_t> cells(CubeLut::kCells, 0);
  for (std::size_t i = 0; i < cells.size(); i += 97) cells[i] = static_cast<std::uint8_t>(1 + i % 7);
  cube.setCells(cells);
  const std::string text = formatLut(cube);
  EXPECT_EQ(text.rfind("naokit-lut 1 cube64\n", 0), 0u);
  const auto back = parseLut(text, "cube.lut");
  auto* c = dynamic_cast<CubeLut*>(back.get());
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->cells(), cells);
}

TEST(LutFile, ErrorsNameFileLineAndField) {
  EXPECT_THAT(lutFileErrorOf(""), HasSubstr("t.lut:0: field 'header'"));
  EXPECT_THAT(lutFileErrorOf("naokit-lut 2 bits\n"), HasSubstr("t.lut:1: field 'version': version 2 is not supported"));
  EXPECT_THAT(lutFileErrorOf("naokit-lut x bits\n"), HasSubstr("t.lut:1: field 'version'"));
  EXPECT_THAT(lutFileErrorOf("\nnaokit-lut 1 sphere\n"), HasSubstr("t.lut:2: field 'kind'"));
  EXPECT_THAT(lutFileErrorOf("hello\n"), HasSubstr("t.lut:1: field 'header'"));
  const std::string h = "naokit-lut 1 bits\nclass green #00a000\n";
  EXPECT_THAT(lutFileErrorOf(h + "range green Y 40-300\n"),
              HasSubstr("t.lut:3: field 'range': value 300 outside 0..255"));
  EXPECT_THAT(lutFileErrorOf(h + "range green Y 50-40\n"), HasSubstr("t.lut:3: field 'range'"));
  EXPECT_THAT(lutFileErrorOf(h + "range green Q 1-2\n"), HasSubstr("t.lut:3: field 'channel'"));
  EXPECT_THAT(lutFileErrorOf(h + "range blue Y 1-2\n"), HasSubstr("t.lut:3: field 'class': unknown class 'blue'"));
  EXPECT_THAT(lutFileErrorOf(h + "bits green Y 00ff\n"), HasSubstr("t.lut:3: field 'bits'"));
  EXPECT_THAT(lutFileErrorOf(h + "bits green Y " + std::string(63, '0') + "g\n"), HasSubstr("t.lut:3: field 'bits'"));
  EXPECT_THAT(lutFileErrorOf("naokit-lut 1 bits\nclass green 00a000\n"), HasSubstr("t.lut:2: field 'colour'"));
  EXPECT_THAT(lutFileErrorOf(h + "class green #ffffff\n"),
              HasSubstr("t.lut:3: field 'class': class 'green' declared twice"));
  EXPECT_THAT(lutFileErrorOf(h + "colour green\n"), HasSubstr("t.lut:3: field 'colour': unknown key"));
  EXPECT_THAT(lutFileErrorOf("naokit-lut 1 bits\n"), HasSubstr("field 'class': no classes"));
  EXPECT_THAT(lutFileErrorOf(h + "cells 262144:0\n"), HasSubstr("t.lut:3: field 'cells'"));
  const std::string c = "naokit-lut 1 cube64\nclass green #00a000\n";
  EXPECT_THAT(lutFileErrorOf(c + "cells 100:0\n"), HasSubstr("field 'cells': the runs cover 100 cells, need 262144"));
  EXPECT_THAT(lutFileErrorOf(c + "cells 262144:2\n"), HasSubstr("t.lut:3: field 'cells': value 2 outside 0..1"));
  EXPECT_THAT(lutFileErrorOf(c + "cells 262144:0 1:0\n"), HasSubstr("t.lut:3: field 'cells': runs go past"));
  EXPECT_THAT(lutFileErrorOf(c + "range green Y 1\n"), HasSubstr("t.lut:3: field 'range'"));
  std::string nine = "naokit-lut 1 bits\n";
  for (int i = 0; i < 9; ++i) nine += "class c" + std::to_string(i) + " #000000\n";
  EXPECT_THAT(lutFileErrorOf(nine), HasSubstr("t.lut:10: field 'class': more than 8 classes"));
}

TEST(LutFile, LoadNamesTheFile) {
  try {
    loadLut("/nonexistent/x.lut");
    FAIL();
  } catch (const LutError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/x.lut"));
  }
}

TEST(LutFile, ShippedLutsLoad) {
  const std::string dir = std::string(NAOKIT_SOURCE_DIR) + "/data/luts/";
  const BitLut field = loadBitLut(dir + "field2009.lut");
  EXPECT_EQ(field.classCount(), 7);
  EXPECT_EQ(field.classes()[0].name, "green");
  const CubeLut fieldCube = loadCubeLut(dir + "field2009-cube.lut");
  EXPECT_EQ(fieldCube.classCount(), 7);
  EXPECT_THROW(loadCubeLut(dir + "field2009.lut"), LutError);
  EXPECT_NO_THROW(loadCubeLut(dir + "bhuman2009-cube.lut"));
  EXPECT_NO_THROW(loadBitLut(dir + "bhuman2009-fit.lut"));
}
