// Scanline segmentation (two-level vertical scanlines) and the two baselines of the thesis's table 8.1:
// whole-image run-length segmentation (CMVision style: classify every pixel, horizontal runs, connected
// components of runs) and grid segmentation (every n-th pixel of every n-th row).
//
// Two-level scanlines: below the field boundary, a scanline every `lowerSpacing` columns from the
// boundary to the image bottom (the ball, lines and robots' feet live there); above it, a scanline every
// `upperSpacing` columns from the goal-height limit down to the boundary (goals and robots stand out
// above the carpet). Along each, runs (start row, end row exclusive, class) of equal class. Blobs join
// runs of one class on neighbouring scanlines of one level whose row ranges overlap.
//
// Hot path: every buffer is sized in the constructor for the image size; segment() allocates nothing.
// When the run buffer is full, segmentation stops and `truncated` is set (cannot happen with the default
// capacity, one run per sample).
#pragma once

#include <cstdint>
#include <vector>

#include "naovi/image.h"
#include "naovi/scan/classifier.h"
#include "naovi/scan/field_boundary.h"

namespace naovi::scan {

struct Run {
  std::int16_t u;      // column (vertical scanlines) or row (horizontal runs: `u` is the row)
  std::int16_t start;  // first sample (row for vertical runs, column for horizontal ones)
  std::int16_t end;    // one past the last sample
  ClassIndex cls;
  std::uint8_t level;  // 0 below the boundary, 1 above (scanlines); 0 for horizontal runs
};

struct Scanline {
  int u = 0, vTop = 0, vBottom = 0;  // rows [vTop, vBottom)
  int firstRun = 0, runCount = 0;
  std::uint8_t level = 0;
};

struct Blob {
  ClassIndex cls = 0;
  int uMin = 0, uMax = 0, vMin = 0, vMax = 0;  // inclusive bounds in luma-sample coordinates
  int runs = 0;
  long samples = 0;  // classified samples in the blob's runs
};

struct ScanlineConfig {
  int lowerSpacing = 4;   // columns between scanlines below the boundary
  int upperSpacing = 16;  // columns between scanlines above it
  int step = 1;           // rows between samples along a scanline
};

class ScanlineSegmenter {
 public:
  // Throws std::invalid_argument for a non-positive size or spacing.
  ScanlineSegmenter(int width, int height, const ScanlineConfig& cfg = {});

  // Segments img along the two-level scanlines under the boundary fb (from findFieldBoundary on the
  // same image). Throws std::invalid_argument when img's size differs from the segmenter's.
  template <class Classifier>
  void segment(const ImageView& img, const FieldBoundary& fb, const Classifier& cls);
  // Joins runs into blobs (classes other than 0); skipClass (e.g. green) is not joined.
  void makeBlobs(ClassIndex skipClass = 0);

  const std::vector<Scanline>& scanlines() const { return lines_; }
  const Run* runs() const { return runs_.data(); }
  int runCount() const { return nRuns_; }
  const Blob* blobs() const { return blobs_.data(); }
  int blobCount() const { return nBlobs_; }
  long samples() const { return samples_; }  // pixels classified by the last segment()
  bool truncated() const { return truncated_; }
  const ScanlineConfig& config() const { return cfg_; }

 private:
  void check(const ImageView& img) const;
  ScanlineConfig cfg_;
  int width_, height_;
  std::vector<Scanline> lines_;
  std::vector<Run> runs_;
  std::vector<int> parent_;  // union-find over runs
  std::vector<int> blobOf_;
  std::vector<Blob> blobs_;
  int nRuns_ = 0, nBlobs_ = 0;
  long samples_ = 0;
  bool truncated_ = false;
};

// Full-image classification into a class map (one byte per luma sample, row-major, width bytes a row).
// The reference the benchmarks compare against; a LUT's own whole-image classify is faster.
template <class Classifier>
void classifyImage(const ImageView& img, const Classifier& cls, std::uint8_t* out) {
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u) out[v * img.width + u] = cls(img, u, v);
}

// The CMVision-style baseline: horizontal runs of a class map, connected components of runs of one
// class overlapping on neighbouring rows (4-connectivity), regions with bounding box and size.
class RunLengthSegmenter {
 public:
  RunLengthSegmenter(int width, int height);
  // classes: width x height bytes (classifyImage's output).
  void segment(const std::uint8_t* classes);
  void makeBlobs(ClassIndex skipClass = 0);
  const Run* runs() const { return runs_.data(); }
  int runCount() const { return nRuns_; }
  const Blob* blobs() const { return blobs_.data(); }
  int blobCount() const { return nBlobs_; }

 private:
  int width_, height_;
  std::vector<Run> runs_;
  std::vector<int> rowStart_;  // first run of each row; rowStart_[height] = nRuns_
  std::vector<int> parent_, blobOf_;
  std::vector<Blob> blobs_;
  int nRuns_ = 0, nBlobs_ = 0;
};

// Grid segmentation: samples every `spacing`-th pixel of every `spacing`-th row, runs along those rows
// (Run.u = row, start/end in columns, end = last sample + spacing, clamped to width).
class GridSegmenter {
 public:
  GridSegmenter(int width, int height, int spacing);
  template <class Classifier>
  void segment(const ImageView& img, const Classifier& cls);
  const Run* runs() const { return runs_.data(); }
  int runCount() const { return nRuns_; }

 private:
  int width_, height_, spacing_;
  std::vector<Run> runs_;
  int nRuns_ = 0;
};

// ---- implementation ----

// Throws std::invalid_argument unless img is valid and width x height.
void checkSegmenterSize(const ImageView& img, int width, int height, const char* who);

template <class Classifier>
void ScanlineSegmenter::segment(const ImageView& img, const FieldBoundary& fb, const Classifier& cls) {
  check(img);
  nRuns_ = 0;
  nBlobs_ = 0;
  samples_ = 0;
  truncated_ = false;
  const int capacity = static_cast<int>(runs_.size());
  for (Scanline& s : lines_) {
    const double uc = s.u + 0.5;
    const int boundary = static_cast<int>(fb.at(uc));
    if (s.level == 0) {
      s.vTop = boundary;
      s.vBottom = height_;
    } else {
      s.vTop = static_cast<int>(fb.limitAt(uc));
      s.vBottom = boundary;
    }
    s.firstRun = nRuns_;
    s.runCount = 0;
    if (s.vTop >= s.vBottom) continue;
    const ColumnWalker<Classifier> col(img, cls, s.u, cfg_.step);
    ClassIndex cur = col.at(s.vTop);
    int start = s.vTop;
    bool full = false;
    col.walk(s.vTop + cfg_.step, s.vBottom, [&](int v, ClassIndex c) {
      if (c != cur) {
        if (nRuns_ == capacity) {
          full = true;
          return false;
        }
        runs_[nRuns_++] = Run{static_cast<std::int16_t>(s.u), static_cast<std::int16_t>(start),
                              static_cast<std::int16_t>(v), cur, s.level};
        ++s.runCount;
        cur = c;
        start = v;
      }
      return true;
    });
    samples_ += 1 + (s.vBottom - s.vTop - 1) / cfg_.step;
    if (full) {
      truncated_ = true;
      return;
    }
    if (nRuns_ == capacity) {
      truncated_ = true;
      return;
    }
    runs_[nRuns_++] = Run{static_cast<std::int16_t>(s.u), static_cast<std::int16_t>(start),
                          static_cast<std::int16_t>(s.vBottom), cur, s.level};
    ++s.runCount;
  }
}

template <class Classifier>
void GridSegmenter::segment(const ImageView& img, const Classifier& cls) {
  checkSegmenterSize(img, width_, height_, "GridSegmenter");
  nRuns_ = 0;
  for (int v = 0; v < height_; v += spacing_) {
    ClassIndex cur = cls(img, 0, v);
    int start = 0;
    for (int u = spacing_; u < width_; u += spacing_) {
      const ClassIndex c = cls(img, u, v);
      if (c != cur) {
        runs_[nRuns_++] =
            Run{static_cast<std::int16_t>(v), static_cast<std::int16_t>(start), static_cast<std::int16_t>(u), cur, 0};
        cur = c;
        start = u;
      }
    }
    runs_[nRuns_++] =
        Run{static_cast<std::int16_t>(v), static_cast<std::int16_t>(start), static_cast<std::int16_t>(width_), cur, 0};
  }
}

}  // namespace naovi::scan
