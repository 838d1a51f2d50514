// Colour classification: the bit-packed 3x256 table of the NaoVi thesis (after CMVision and Sen and
// Bailey) and a full 64x64x64 table (as B-Human 2009), behind one interface.
//
// A LUT holds up to 8 colour classes. Each class has a name and a display colour (both from the LUT
// file, so other fields can define their own classes) and one bit of the class mask.
//
//   BitLut  (768 bytes): mask(y, u, v) = Y[y] & U[u] & V[v], each class a box (or a union of boxes
//           per channel) in YUV.
//   CubeLut (262144 bytes): one class index per cell, indexed [y / 4][u / 4][v / 4].
//
// Both answer mask(y, u, v) (bit i set = class i + 1) and classIndex(y, u, v) (0 = no class, else the
// 1-based index of the class in the LUT). When a BitLut mask has more than one bit set, classIndex is
// the class that comes first in the LUT's priority order, which is the class order unless the file
// says otherwise (docs/lut-format.md); a CubeLut cell holds exactly one class, so its mask has at most
// one bit. Class indices and masks are the same numbers for every image stage (classify, scanlines).
//
// Per-pixel calls on a BitLut& or CubeLut& are inline (the classes are final); the row and image
// functions are the fast paths and allocate nothing (except the overloads that return a ClassImage).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "naovi/image.h"
#include "naovi/yuv.h"

namespace naovi::color {

inline constexpr int kMaxClasses = 8;
using ClassMask = std::uint8_t;  // bit i = class index i + 1

struct ColorClass {
  std::string name;
  Rgb display{0, 0, 0};  // colour used to draw the class (naovi lut show, debug images)
};

// The classes of the 2009 Standard Platform League field, in the default order:
// green (field), white (lines), orange (ball), yellow and blue (goals), red and robotblue (team markers).
std::vector<ColorClass> defaultClasses2009();

// What a whole-image or row classification writes per luma sample.
enum class ClassOutput : std::uint8_t {
  Index,  // 0 = no class, else the 1-based class index
  Mask,   // the class bitmask
};

// One byte per luma sample, tightly packed (stride = width).
struct ClassImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> data;
  std::uint8_t at(int u, int v) const { return data[static_cast<std::size_t>(v) * width + u]; }
};

// A LUT error: what was wrong and where (file, line, field), in what().
class LutError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The common interface. Per-pixel calls through a Classifier& are virtual; call them on the concrete
// BitLut / CubeLut, or use the row and image functions, in loops.
class Classifier {
 public:
  virtual ~Classifier() = default;
  const std::vector<ColorClass>& classes() const { return classes_; }
  int classCount() const { return static_cast<int>(classes_.size()); }
  // 1-based index of the class with this name, 0 if there is none.
  int findClass(const std::string& name) const;

  virtual ClassMask mask(std::uint8_t y, std::uint8_t u, std::uint8_t v) const = 0;
  virtual std::uint8_t classIndex(std::uint8_t y, std::uint8_t u, std::uint8_t v) const = 0;
  // The 1-based index that a mask stands for (the priority rule above); 0 for mask 0.
  std::uint8_t indexOfMask(ClassMask m) const { return maskToIndex_[m]; }

  // One macropixel (4 bytes in the given format) into out[0], out[1] (the two luma samples).
  void classifyPair(const std::uint8_t* macropixel, PixelFormat format, std::uint8_t out[2],
                    ClassOutput what = ClassOutput::Index) const;
  // `width` luma samples (even) of one row into out[0 .. width).
  virtual void classifyRow(const std::uint8_t* row, int width, PixelFormat format, std::uint8_t* out,
                           ClassOutput what = ClassOutput::Index) const = 0;
  // A whole image into out (outStride bytes from row to row, at least img.width). Throws
  // std::invalid_argument for an invalid view.
  virtual void classify(const ImageView& img, std::uint8_t* out, std::ptrdiff_t outStride,
                        ClassOutput what = ClassOutput::Index) const;
  ClassImage classify(const ImageView& img, ClassOutput what = ClassOutput::Index) const;

 protected:
  Classifier() = default;
  // Sets the classes (1..8, names unique and non-empty) and the priority order (class indices,
  // 1-based, a permutation of 1..n; empty = class order). Throws LutError.
  void setClasses(std::vector<ColorClass> classes, std::vector<int> priority = {});
  const std::vector<int>& priority() const { return priority_; }

  std::vector<ColorClass> classes_;
  std::vector<int> priority_;
  std::array<std::uint8_t, 256> maskToIndex_{};
};

// The bit-packed table: three 256-entry tables of class bitmasks.
class BitLut final : public Classifier {
 public:
  BitLut();  // the 2009 classes, every table entry 0 (classifies nothing)
  // Throws LutError for no classes, more than 8, empty or duplicate names, or a bad priority list.
  explicit BitLut(std::vector<ColorClass> classes, std::vector<int> priority = {});

  ClassMask mask(std::uint8_t y, std::uint8_t u, std::uint8_t v) const override {
    return static_cast<ClassMask>(y_[y] & u_[u] & v_[v]);
  }
  std::uint8_t classIndex(std::uint8_t y, std::uint8_t u, std::uint8_t v) const override {
    return maskToIndex_[mask(y, u, v)];
  }
  void classifyRow(const std::uint8_t* row, int width, PixelFormat format, std::uint8_t* out,
                   ClassOutput what = ClassOutput::Index) const override;
  void classify(const ImageView& img, std::uint8_t* out, std::ptrdiff_t outStride,
                ClassOutput what = ClassOutput::Index) const override;
  using Classifier::classify;

  // The raw tables (channel 0 = Y, 1 = U, 2 = V). Editing them directly is allowed; call
  // tablesChanged() afterwards so the fast path's widened copies follow.
  const std::array<std::uint8_t, 256>& table(int channel) const { return channel == 0 ? y_ : (channel == 1 ? u_ : v_); }
  std::array<std::uint8_t, 256>& table(int channel) { return channel == 0 ? y_ : (channel == 1 ? u_ : v_); }
  void tablesChanged();
  // Sets class `index` (1-based) in channel `channel` for the values lo..hi (inclusive) to `on`.
  void setRange(int index, int channel, int lo, int hi, bool on = true);
  // Sets the box [y0,y1] x [u0,u1] x [v0,v1] for class `index`, clearing the rest of its bits.
  void setBox(int index, int y0, int y1, int u0, int u1, int v0, int v1);
  // The 768 bytes Y[0..255], U[0..255], V[0..255].
  std::array<std::uint8_t, 768> bytes() const;
  const std::vector<int>& priorityOrder() const { return priority(); }

  // Reference version of classifyRow (one pixel at a time through mask()), for tests and benchmarks.
  void classifyRowReference(const std::uint8_t* row, int width, PixelFormat format, std::uint8_t* out,
                            ClassOutput what) const;

 private:
  std::array<std::uint8_t, 256> y_{}, u_{}, v_{};
  // Widened copies for the mask fast path (docs/lut-format.md, "Fast path"): four pixels per 32-bit
  // word (8 KB, derived from the 768 bytes above; the index path reads the 768 bytes themselves).
  std::array<std::array<std::uint32_t, 256>, 4> y4_{};
  std::array<std::array<std::uint32_t, 256>, 2> u2_{}, v2_{};
};

// The full table: 64 x 64 x 64 cells of class indices, indexed [y >> 2][u >> 2][v >> 2].
class CubeLut final : public Classifier {
 public:
  static constexpr int kSide = 64;
  static constexpr std::size_t kCells = static_cast<std::size_t>(kSide) * kSide * kSide;
  static std::size_t cellOf(std::uint8_t y, std::uint8_t u, std::uint8_t v) {
    return (static_cast<std::size_t>(y >> 2) << 12) | (static_cast<std::size_t>(u >> 2) << 6) | (v >> 2);
  }

  CubeLut();  // the 2009 classes, every cell 0
  explicit CubeLut(std::vector<ColorClass> classes);

  ClassMask mask(std::uint8_t y, std::uint8_t u, std::uint8_t v) const override {
    return indexToMask_[cells_[cellOf(y, u, v)]];
  }
  std::uint8_t classIndex(std::uint8_t y, std::uint8_t u, std::uint8_t v) const override {
    return cells_[cellOf(y, u, v)];
  }
  void classifyRow(const std::uint8_t* row, int width, PixelFormat format, std::uint8_t* out,
                   ClassOutput what = ClassOutput::Index) const override;
  using Classifier::classify;

  // Cell access by cell coordinates (0..63 each). set() throws std::out_of_range for an index above
  // classCount().
  std::uint8_t cell(int yc, int uc, int vc) const {
    return cells_[(static_cast<std::size_t>(yc) << 12) | (static_cast<std::size_t>(uc) << 6) | vc];
  }
  void set(int yc, int uc, int vc, std::uint8_t index);
  const std::vector<std::uint8_t>& cells() const { return cells_; }
  // Replaces all cells; throws LutError for a wrong size or an index above classCount().
  void setCells(std::vector<std::uint8_t> cells);

 private:
  std::vector<std::uint8_t> cells_;
  std::array<std::uint8_t, 256> indexToMask_{};
};

// ---- Files (docs/lut-format.md) ----------------------------------------------------------------
// Both forms are text, first line "naokit-lut <version> <kind>" with kind "bits" (BitLut) or "cube64"
// (CubeLut). Load errors (LutError) name the file, the line and the field.
enum class LutKind : std::uint8_t { Bits, Cube64 };

BitLut loadBitLut(const std::string& path);
CubeLut loadCubeLut(const std::string& path);
// Either kind, by the file's header.
std::unique_ptr<Classifier> loadLut(const std::string& path);
// Parse from text; `name` is used in error messages in place of a file name.
std::unique_ptr<Classifier> parseLut(const std::string& text, const std::string& name);

void saveLut(const BitLut& lut, const std::string& path, const std::string& comment = {});
void saveLut(const CubeLut& lut, const std::string& path, const std::string& comment = {});
std::string formatLut(const BitLut& lut, const std::string& comment = {});
std::string formatLut(const CubeLut& lut, const std::string& comment = {});

// ---- B-Human 2009 ------------------------------------------------------------------------------
// B-Human's classes in their coltable.c64 numbering: 0 none, 1 orange, 2 yellow, 3 blue, 4 white,
// 5 green, 6 black, 7 red, 8 robotBlue.
// Imports coltable.c64 (runs of uint32 little-endian length, uint8 class; each run writes
// pos..pos+length and then advances pos by length, so its last entry is overwritten by the next run)
// as a CubeLut with the 2009 classes (defaultClasses2009()); B-Human's black has no class here and
// maps to 0. Throws LutError naming the byte offset for truncated data, an unknown class or a table
// that does not fill 64^3 cells.
CubeLut importBHumanColTable(const std::string& path);
CubeLut parseBHumanColTable(const std::vector<std::uint8_t>& bytes, const std::string& name);

// ---- Fitting a BitLut to a CubeLut -------------------------------------------------------------
// For each class independently: the Y, U and V ranges (one interval each, in steps of the cube's
// cells) that maximise  (cells of the class inside the box) - penalty * (cells of other classes or
// of no class inside the box), weighted by `weights` (per cell, e.g. how often the colour occurs in
// real frames; empty = every cell 1). Exhaustive over U and V intervals, Y by a 1-D maximum-sum
// search for each (U, V) interval pair. Class order and names are kept.
struct FitOptions {
  double penalty = 1.0;
  std::vector<double> weights;  // empty or CubeLut::kCells entries
};
BitLut fitBitLut(const CubeLut& cube, const FitOptions& options = {});

}  // namespace naovi::color
