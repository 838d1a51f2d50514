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
// Sampling along a scanline: the grid rows (below the boundary the first `fineRows` rows every row,
// then every `step` rows; above it every `step` rows) and, with `refine`, the rows between two grid
// samples of different class, so that edges are exact (ScanlineConfig). samples() counts both.
//
// Hot path: every buffer is sized in the constructor for the image size; segment() allocates nothing.
// The run buffer holds one run per possible sample of every scanline, so it cannot overflow;
// `truncated` stays for callers and is always false.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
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
  // The coarsest column spacing this scanline belongs to: its level's spacing on the fixed grid; on the
  // adaptive grid the column is present in the rows whose spacing (spacingAt) is at most this.
  int spacing = 0;
  // Adaptive grid: a line column (sampled with the line step, Band::lineStep) or a ball column (the
  // ball step, Band::step). True on the fixed grid (every column has the one step there).
  bool lineColumn = true;
};

struct Blob {
  ClassIndex cls = 0;
  int uMin = 0, uMax = 0, vMin = 0, vMax = 0;  // inclusive bounds in luma-sample coordinates
  int runs = 0;
  long samples = 0;  // classified grid samples in the blob's runs (refinement rows not counted)
};

struct ScanlineConfig {
  int lowerSpacing = 4;   // columns between scanlines below the boundary
  int upperSpacing = 16;  // columns between scanlines above it
  int step = 1;           // rows between samples along a scanline
  // Below the boundary, the first `fineRows` rows of each scanline are sampled every row and the rest
  // every `step` rows: far objects are small and sit just under the boundary (docs/vision.md,
  // Performance, measures what a coarse step loses there). 0: every `step` rows throughout.
  int fineRows = 0;
  // Where two consecutive grid samples (`step` rows apart) differ in class, the rows between them are
  // classified too: every edge is then found to the row, and a run is missed only when it lies wholly
  // between two grid samples of one class (so every run of at least `step` rows is found, with its
  // exact start and end). false: the runs' edges lie on the grid rows (the old behaviour).
  bool refine = true;

  // ---- The camera-aware grid (off by default; docs/vision.md, "Adaptive scan grid") ----
  // With `adaptive` and a camera passed to segment(), the scanlines below the boundary follow the
  // distance each image row sees: per band of `bandRows` rows, from the camera model, the image width of
  // the smallest ball that reaches into the band (the farthest one: its ground contact on the band's
  // top row) and the vertical extent of a field line lying across the view there. The columns are then
  // spaced `ballFraction` x ball width apart (rounded down to a power-of-two multiple of minSpacing,
  // clamped to [minSpacing, maxSpacing]; the columns nest, so a column present near the bottom of the
  // image runs up to the boundary) and sampled every `lineFraction` x line extent rows (rounded down to a power of two,
  // clamped to [1, maxStep]). `lowerSpacing` stays the anchor: the columns are those of the fixed grid
  // at lowerSpacing and their power-of-two refinements (u = lowerSpacing / 2 mod s for spacing s), so
  // without a camera (nullptr) the adaptive segmenter samples exactly the fixed grid's columns and rows.
  // `fineRows` does not apply to the adaptive rows; above the boundary nothing changes.
  //
  // The step is split by object (docs/vision.md, "Split grid"): a ball is round, so the ball columns
  // are sampled every `ballStepFraction` x the ball's image height rows (with refine, every run of the
  // ball at least that long is found: a chord of at least half its height); a field line is thin
  // vertically far away but long, so only the sparse line columns (about `lineColumns` across the
  // image: the largest power-of-two multiple of minSpacing not above width / lineColumns, anchored like
  // the others) are sampled with the fine line step (never coarser than the ball step). The line
  // detector needs LineConfig::minPoints = 6 edge points a line: every line piece that spans at least
  // 6 / lineColumns of the width (30 % at 20) gets them from the line columns alone; steeper pieces are
  // long in rows and are found by the ball columns' step too. ballStepFraction 0: every column has the
  // line step (the single-step grid of the fourth pass); lineColumns 0: every column is a line column.
  // The grid is recomputed only when the camera moved: while every rotation entry of the camera pose
  // is within gridTolerance_px / f of the last computed grid's and the height within h gridTolerance_px
  // / f (f = max(fx, fy)), so that the ground's image moved by about gridTolerance_px or less, and the
  // intrinsics are the same, the last grid is reused (0: recompute every frame).
  bool adaptive = false;
  double ballStepFraction = 0.5;
  int lineColumns = 20;
  double gridTolerance_px = 0.5;
  double ballDiameter = 0.10;  // metres: the modern SPL ball (0.065 for the 2009 orange ball)
  double lineWidth = 0.05;     // metres: SPL field lines (2009 and later)
  double ballFraction = 0.5;   // column spacing over the ball's width: at least 2 columns cross every ball
  double lineFraction = 1.0;   // rows between samples over a line's extent: with refine, 1 sample in a run finds it
  int minSpacing = 2;          // columns; lowerSpacing / minSpacing and maxSpacing / lowerSpacing powers of two
  int maxSpacing = 16;
  int maxStep = 8;  // rows
  int bandRows = 8;
};

class ScanlineSegmenter {
 public:
  // Throws std::invalid_argument for a non-positive size or spacing.
  ScanlineSegmenter(int width, int height, const ScanlineConfig& cfg = {});

  // Segments img along the two-level scanlines under the boundary fb (from findFieldBoundary on the
  // same image). Throws std::invalid_argument when img's size differs from the segmenter's.
  // Runs are found by comparing ScanKey keys (for the bit-packed LUT the class mask, so that the
  // mask-to-index lookup happens only where the mask changes); same results as segmentReference.
  template <class Classifier>
  void segment(const ImageView& img, const FieldBoundary& fb, const Classifier& cls);
  // The plain version: one scanline after the other, walking down its column (the reference that
  // segment() is tested against; same outputs, slower: every sample is a new row).
  template <class Classifier>
  void segmentReference(const ImageView& img, const FieldBoundary& fb, const Classifier& cls);
  // The same with the camera-aware grid when config().adaptive and camera is not null (the grid is
  // computed from the camera for this frame); otherwise the fixed grid, exactly as segment() above.
  // camera must describe img (same size).
  template <class Classifier>
  void segment(const ImageView& img, const FieldBoundary& fb, const Classifier& cls,
               const geometry::CameraModel* camera);
  template <class Classifier>
  void segmentReference(const ImageView& img, const FieldBoundary& fb, const Classifier& cls,
                        const geometry::CameraModel* camera);
  // Joins runs into blobs (classes other than 0); skipClass (e.g. green) is not joined. On the adaptive
  // grid, a column's neighbours at row v are the columns spacingAt(0, v) away.
  void makeBlobs(ClassIndex skipClass = 0);

  // The grid of the last segment(): the column spacing at row v for a level (the level's fixed spacing
  // unless the adaptive grid was used, then the band's spacing below the boundary) and the rows between
  // samples there (the coarse step; fine rows and refinement aside).
  int spacingAt(int level, int v) const;
  // The coarsest step at row v (the ball columns' on the split adaptive grid) and scanline s's step.
  int stepAt(int level, int v) const;
  int stepAt(const Scanline& s, int v) const;
  // Times the adaptive grid was computed from a camera (the rest of the segment calls reused it).
  long gridComputations() const { return gridComputations_; }
  bool adaptiveActive() const { return gridOn_; }
  // The adaptive grid's bands computed by the last segment with a camera (for tests and the docs):
  // per band of config().bandRows rows, the ball width and line extent the grid was designed for
  // (pixels; 0 when the band reaches the horizon: it is then sampled finest).
  struct Band {
    double ballWidth_px = 0, ballHeight_px = 0, lineExtent_px = 0;
    // After the monotone pass (never coarser than the band below): the column spacing, the ball
    // columns' step and the line columns' step (at most `step`).
    int spacing = 0, step = 0, lineStep = 0;
  };
  const std::vector<Band>& bands() const { return bands_; }

  const std::vector<Scanline>& scanlines() const { return lines_; }
  const Run* runs() const { return runs_.data(); }
  int runCount() const { return nRuns_; }
  const Blob* blobs() const { return blobs_.data(); }
  int blobCount() const { return nBlobs_; }
  long samples() const { return samples_; }  // pixels classified by the last segment()
  bool truncated() const { return truncated_; }
  const ScanlineConfig& config() const { return cfg_; }
  // Capacity of the run buffer: runCount() never exceeds it (one run per row of every scanline).
  std::size_t maxRuns() const { return runs_.size(); }
  // Grid samples of scanline s in rows [a, b) (refinement rows not counted).
  long samplesIn(const Scanline& s, int a, int b) const;

 private:
  void check(const ImageView& img) const;
  // Sets vTop/vBottom of every scanline from the boundary; resets the counters.
  void setBounds(const FieldBoundary& fb);
  // Computes the adaptive grid from camera (or switches it off: nullptr or !cfg_.adaptive).
  void setGrid(const geometry::CameraModel* camera);
  // The adaptive grid's rows: segments [segStart_[i], segStart_[i + 1]) sampled every segStep_[i] rows
  // (the segment's first row is a grid row); the scanline's vTop is always sampled.
  int nextGridRow(int r, int sched) const;  // first grid row after r (adaptive; schedule 0 line, 1 ball)
  long adaptiveSamplesIn(const Scanline& s, int a, int b) const;
  // First row of the coarse part of scanline s (its vTop when it has no fine part).
  int coarseFrom(const Scanline& s) const {
    return s.level == 0 && cfg_.fineRows > 0 ? s.vTop + cfg_.fineRows : s.vTop;
  }
  // Grid samples of scanline s (vTop < vBottom): the fine rows (at least vTop), then every step-th row.
  long gridSamples(const Scanline& s) const {
    if (gridOn_ && s.level == 0) return adaptiveSamplesIn(s, s.vTop, s.vBottom);
    const int f = coarseFrom(s), fineEnd = std::min(f, s.vBottom), coarse0 = f > s.vTop ? f : s.vTop + cfg_.step;
    return std::max(fineEnd - s.vTop, 1) + (coarse0 < s.vBottom ? (s.vBottom - 1 - coarse0) / cfg_.step + 1 : 0);
  }
  // One scanline's runs into out (returns the end); adds the refinement rows to samples_.
  template <class Classifier>
  Run* walkPlain(const ImageView& img, const Classifier& cls, const Scanline& s, Run* out);
  template <int OY, int OU, int OV, class Classifier>
  Run* walkColumn(const Classifier& cls, const std::uint8_t* col, std::ptrdiff_t stride, const Scanline& s, Run* out);
  template <bool Yuyv, class Classifier>
  Run* walkLower(const Classifier& cls, const ImageView& img, Run* out);
  template <bool Yuyv, class Classifier>
  Run* walkUpper(const Classifier& cls, const ImageView& img, Run* out);
  // Adaptive grid (cfg_.adaptive): level-0 columns at finest spacing, their coarseness in Scanline::spacing.
  bool gridOn_ = false;
  int nLower_ = 0;               // level-0 scanlines (the first nLower_ of lines_)
  std::vector<Band> bands_;      // per band of bandRows rows
  std::vector<int> spacingEnd_;  // per power of two c (index log2 c): rows where spacing <= c minSpacing end
  // Step segments per schedule (0: line columns, 1: ball columns; segStart_ has one more entry: the
  // image height).
  std::vector<int> segStart_[2], segStep_[2];
  int nSeg_[2] = {0, 0};
  std::vector<int> levelOf_;  // per scanline: log2(spacing / minSpacing)
  // The fast walk's form of the same rows, per schedule: every grid row of the image in order
  // (gridRows_, with the image height after the last), the index of the first grid row at or below each
  // row r (gridIndex_[r], r = 0 .. height), and each grid row's byte offset for the image stride
  // offStride_ (rowOff_; set by setRowOffsets when the stride or the grid changes). The walk then
  // addresses its samples through the table: no per-segment set-up, and the previous grid row of a
  // sample (refinement) is the table's previous entry.
  std::vector<std::int16_t> gridRows_[2];
  std::vector<int> gridIndex_[2];
  std::vector<std::ptrdiff_t> rowOff_[2];
  std::ptrdiff_t offStride_ = -1;
  void setRowOffsets(std::ptrdiff_t stride);
  // Per lower scanline, the row where it ends (before the boundary is applied): [0] without a camera
  // (the fixed grid: the image height; the adaptive segmenter's finer columns: 0), [1] on the adaptive
  // grid (the end of the rows of its spacing; set by setGrid).
  std::vector<int> lowerEnd_[2];
  // The camera the grid was last computed for (gridTolerance_px).
  bool gridValid_ = false;
  double gridR_[9] = {}, gridH_ = 0;
  geometry::Intrinsics gridK_;
  long gridComputations_ = 0;
  std::vector<long> runSamples_;  // samples per run (makeBlobs)
  ScanlineConfig cfg_;
  std::size_t perLine_ = 0;  // run slots per scanline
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

// Blobs of a segmenter's runs, into buffers of its own: the same as ScanlineSegmenter::makeBlobs, for
// a segmenter that is shared read-only (e.g. the detection pipeline's). Sized for seg on first use
// (or when seg.maxRuns() grows); then allocates nothing.
class ScanlineBlobs {
 public:
  void form(const ScanlineSegmenter& seg, ClassIndex skipClass = 0);
  const Blob* blobs() const { return blobs_.data(); }
  int blobCount() const { return nBlobs_; }

 private:
  std::vector<int> parent_, blobOf_;
  std::vector<long> runSamples_;
  std::vector<Blob> blobs_;
  int nBlobs_ = 0;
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
Run* ScanlineSegmenter::walkPlain(const ImageView& img, const Classifier& cls, const Scanline& s, Run* out) {
  const int f = coarseFrom(s), step = cfg_.step;
  ClassIndex cur = cls(img, s.u, s.vTop);
  int start = s.vTop;
  auto emit = [&](int v, ClassIndex c) {
    *out++ = Run{static_cast<std::int16_t>(s.u), static_cast<std::int16_t>(start), static_cast<std::int16_t>(v), cur,
                 s.level};
    cur = c;
    start = v;
  };
  const bool adaptive = gridOn_ && s.level == 0;
  const int sched = s.lineColumn ? 0 : 1;
  auto next = [&](int v) { return adaptive ? nextGridRow(v, sched) : v + (v < f ? 1 : step); };
  // The grid rows one after the other; where the class differs from the previous grid row's and the
  // two are more than one row apart, the rows between them first (refine).
  for (int prev = s.vTop, v = next(s.vTop); v < s.vBottom; prev = v, v = next(v)) {
    const ClassIndex c = cls(img, s.u, v);
    if (c == cur) continue;
    if (cfg_.refine)
      for (int r = prev + 1; r < v; ++r) {
        ++samples_;
        const ClassIndex cr = cls(img, s.u, r);
        if (cr != cur) emit(r, cr);
      }
    if (c != cur) emit(v, c);
  }
  emit(s.vBottom, cur);
  return out;
}

template <class Classifier>
void ScanlineSegmenter::segmentReference(const ImageView& img, const FieldBoundary& fb, const Classifier& cls) {
  segmentReference(img, fb, cls, nullptr);
}

template <class Classifier>
void ScanlineSegmenter::segmentReference(const ImageView& img, const FieldBoundary& fb, const Classifier& cls,
                                         const geometry::CameraModel* camera) {
  check(img);
  setGrid(camera);
  setBounds(fb);
  for (Scanline& s : lines_) {
    s.firstRun = nRuns_;
    s.runCount = 0;
    if (s.vTop >= s.vBottom) continue;
    samples_ += gridSamples(s);
    Run* const first = runs_.data() + nRuns_;
    s.runCount = static_cast<int>(walkPlain(img, cls, s, first) - first);
    nRuns_ += s.runCount;
  }
}

// The state of one scanline's walk that only the (rare) class changes touch: kept out of the sample
// loop's registers, and everything keyChanged needs, so that its call passes few arguments.
struct ColumnRuns {
  Run* out;
  const std::uint8_t* col;  // the column's first byte (row 0)
  std::ptrdiff_t stride;
  std::uint64_t tag;  // the run's column and level as they sit in a Run's bytes (runBits)
  long refined;       // rows sampled by refinement
  int start;
  ClassIndex cur;
  bool refine;
  // A Run's 8 bytes as one little-endian word: u, start, end (int16), cls, level (bytes).
  static std::uint64_t runBits(int u, int start, int end, ClassIndex cls, std::uint8_t level) {
    return static_cast<std::uint16_t>(u) | std::uint64_t{static_cast<std::uint16_t>(start)} << 16 |
           std::uint64_t{static_cast<std::uint16_t>(end)} << 32 | std::uint64_t{cls} << 48 | std::uint64_t{level} << 56;
  }
  void emit(int v, ClassIndex c) {
    if constexpr (kOneWordRuns) {
      const std::uint64_t w = tag | runBits(0, start, v, cur, 0);
      std::memcpy(out++, &w, sizeof w);
    } else {
      *out++ = Run{static_cast<std::int16_t>(tag & 0xffff), static_cast<std::int16_t>(start),
                   static_cast<std::int16_t>(v), cur, static_cast<std::uint8_t>(tag >> 56)};
    }
    cur = c;
    start = v;
  }
  static constexpr bool kOneWordRuns = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__ && sizeof(Run) == 8 &&
                                       offsetof(Run, start) == 2 && offsetof(Run, end) == 4 &&
                                       offsetof(Run, cls) == 6 && offsetof(Run, level) == 7;
};

// The rows [v0, vEnd) one by one from key `key` (the key of row v0 - 1); returns the last row's key.
template <int OY, int OU, int OV, class Classifier, class Key>
__attribute__((always_inline)) inline Key scanRows(ColumnRuns& st, const Classifier& cls, int v0, int vEnd, Key key) {
  using SK = ScanKey<Classifier>;
  const std::ptrdiff_t stride = st.stride;
  const std::uint8_t* q = st.col + static_cast<std::ptrdiff_t>(v0) * stride;
  for (int v = v0; v < vEnd; ++v, q += stride) {
    const Key k = SK::key(cls, q[OY], q[OU], q[OV]);
    if (k == key) continue;
    key = k;
    const ClassIndex c = SK::classOf(cls, k);
    if (c != st.cur) st.emit(v, c);
  }
  return key;
}

// A new key k at grid row v (the previous grid row is prev, whose key was `key`): a run starts where
// the class changes; with refinement the rows between prev and v are scanned first for the exact edge.
template <int OY, int OU, int OV, class Classifier, class Key>
__attribute__((noinline)) Key keyChanged(ColumnRuns& st, const Classifier& cls, int prev, int v, Key key, Key k) {
  using SK = ScanKey<Classifier>;
  const ClassIndex c = SK::classOf(cls, k);
  if (c == st.cur) return k;
  if (st.refine && v - prev > 1) {
    st.refined += v - prev - 1;
    scanRows<OY, OU, OV>(st, cls, prev + 1, v, key);
    if (c == st.cur) return k;
  }
  st.emit(v, c);
  return k;
}

template <int OY, int OU, int OV, class Classifier>
__attribute__((noinline)) Run* ScanlineSegmenter::walkColumn(const Classifier& classifier, const std::uint8_t* col,
                                                             std::ptrdiff_t stride, const Scanline& s, Run* out) {
  const Classifier cls = classifier;  // a local copy: the run stores cannot change its table pointer
  using SK = ScanKey<Classifier>;
  using Key = decltype(SK::key(cls, 0, 0, 0));
  const int step = cfg_.step;
  // Grid rows: vTop, vTop + 1 .. fineEnd - 1 (the fine part), then coarse0, coarse0 + step, ...
  const int f = coarseFrom(s);
  const int fineEnd = std::min(f, s.vBottom);
  const int coarse0 = f > s.vTop ? f : s.vTop + step;
  const std::uint8_t* p = col + static_cast<std::ptrdiff_t>(s.vTop) * stride;
  Key key = SK::key(cls, p[OY], p[OU], p[OV]);
  ColumnRuns st{out,        col, stride, ColumnRuns::runBits(s.u, 0, 0, 0, s.level), 0, s.vTop, SK::classOf(cls, key),
                cfg_.refine};
  key = scanRows<OY, OU, OV>(st, cls, s.vTop + 1, fineEnd, key);
  if (coarse0 < s.vBottom) {
    // The sample loop: three byte loads, three table loads, a compare; everything else is in
    // keyChanged.
    const std::ptrdiff_t inc = stride * step;
    const std::uint8_t* q = col + static_cast<std::ptrdiff_t>(coarse0) * stride;
    int v = coarse0;
    if (v < s.vBottom) {
      const Key k = SK::key(cls, q[OY], q[OU], q[OV]);
      if (k != key) key = keyChanged<OY, OU, OV>(st, cls, f > s.vTop ? fineEnd - 1 : s.vTop, v, key, k);
      v += step;
      q += inc;
    }
    for (const int vEnd = s.vBottom; v < vEnd; v += step, q += inc) {
      const Key k = SK::key(cls, q[OY], q[OU], q[OV]);
      if (__builtin_expect(k != key, 0)) key = keyChanged<OY, OU, OV>(st, cls, v - step, v, key, k);
    }
  }
  st.emit(s.vBottom, st.cur);
  samples_ += st.refined;
  return st.out;
}

// The adaptive grid's column walk: the schedule's grid rows below vTop through the row table (each
// sample one table load more than walkColumn's, no per-segment set-up), the same keyChanged. The
// grid rows [j0, j1) are those in (vTop, vBottom); the previous grid row of the first one is vTop
// (j0 >= 1 and rows[j0 - 1] <= vTop: row 0 is a grid row).
template <int OY, int OU, int OV, class Classifier>
__attribute__((always_inline)) inline void walkAdaptiveColumn(const Classifier& cls, ColumnRuns& st, const Scanline& s,
                                                              const int* index, const std::ptrdiff_t* off,
                                                              const std::int16_t* rows, long& samples) {
  using SK = ScanKey<Classifier>;
  using Key = decltype(SK::key(cls, 0, 0, 0));
  const int top = s.vTop;
  const std::uint8_t* const col = st.col;
  const std::uint8_t* p = col + static_cast<std::ptrdiff_t>(top) * st.stride;
  Key key = SK::key(cls, p[OY], p[OU], p[OV]);
  st.start = top;
  st.cur = SK::classOf(cls, key);
  st.refined = 0;
  const int j0 = index[top + 1], j1 = index[s.vBottom];
  const auto edge = [&](std::ptrdiff_t j, Key k) {
    key = keyChanged<OY, OU, OV>(st, cls, std::max<int>(rows[j - 1], top), rows[j], key, k);
  };
  // Two samples an iteration (one loop test and one branch for both).
  const std::ptrdiff_t *o = off + j0, *const last = off + (j1 - 1);
  for (; o < last; o += 2) {
    const std::uint8_t* q0 = col + o[0];
    const std::uint8_t* q1 = col + o[1];
    const Key k0 = SK::key(cls, q0[OY], q0[OU], q0[OV]);
    const Key k1 = SK::key(cls, q1[OY], q1[OU], q1[OV]);
    if (__builtin_expect((k0 != key) | (k1 != key), 0)) {
      const std::ptrdiff_t j = o - off;
      if (k0 != key) edge(j, k0);
      if (k1 != key) edge(j + 1, k1);
    }
  }
  if (o == last) {
    const std::uint8_t* q = col + *o;
    const Key k = SK::key(cls, q[OY], q[OU], q[OV]);
    if (k != key) edge(o - off, k);
  }
  st.emit(s.vBottom, st.cur);
  samples += 1 + (j1 - j0) + st.refined;
}

// All lower scanlines of the adaptive grid in one call: the tables, the classifier and the loop state
// stay in registers from one column to the next (a call per column cost about 100 instructions of
// set-up and spills).
template <bool Yuyv, class Classifier>
__attribute__((noinline)) Run* ScanlineSegmenter::walkLower(const Classifier& classifier, const ImageView& img,
                                                            Run* out) {
  const Classifier cls = classifier;  // a local copy: the walk's stores cannot change its table pointer
  const int* const index[2] = {gridIndex_[0].data(), gridIndex_[1].data()};
  const std::ptrdiff_t* const off[2] = {rowOff_[0].data(), rowOff_[1].data()};
  const std::int16_t* const rows[2] = {gridRows_[0].data(), gridRows_[1].data()};
  Run* const base = runs_.data();
  long samples = 0;
  ColumnRuns st{out, img.data, img.stride, 0, 0, 0, 0, cfg_.refine};  // the per-column fields set per column
  for (Scanline *s = lines_.data(), *const e = s + nLower_; s < e; ++s) {
    s->firstRun = static_cast<int>(st.out - base);
    s->runCount = 0;
    if (s->vTop >= s->vBottom) continue;
    const int k = s->lineColumn ? 0 : 1;
    st.col = img.data + 4 * (s->u >> 1);
    st.tag = ColumnRuns::runBits(s->u, 0, 0, 0, s->level);
    if ((s->u & 1) != 0)
      walkAdaptiveColumn<Yuyv ? 2 : 3, Yuyv ? 1 : 0, Yuyv ? 3 : 2>(cls, st, *s, index[k], off[k], rows[k], samples);
    else
      walkAdaptiveColumn<Yuyv ? 0 : 1, Yuyv ? 1 : 0, Yuyv ? 3 : 2>(cls, st, *s, index[k], off[k], rows[k], samples);
    s->runCount = static_cast<int>(st.out - base) - s->firstRun;
  }
  samples_ += samples;
  return st.out;
}

// All upper scanlines in one call, as walkLower: above the boundary the grid rows are vTop, vTop +
// step, ... (no fine rows: coarseFrom is vTop), so each column is walkColumn's coarse loop with the
// previous grid row v - step throughout; the samples are gridSamples' count plus the refined rows.
template <bool Yuyv, class Classifier>
__attribute__((noinline)) Run* ScanlineSegmenter::walkUpper(const Classifier& classifier, const ImageView& img,
                                                            Run* out) {
  const Classifier cls = classifier;  // a local copy: the walk's stores cannot change its table pointer
  using SK = ScanKey<Classifier>;
  using Key = decltype(SK::key(cls, 0, 0, 0));
  Run* const base = runs_.data();
  const int step = cfg_.step;
  const std::ptrdiff_t stride = img.stride, inc = stride * step;
  long samples = 0;
  ColumnRuns st{out, img.data, stride, 0, 0, 0, 0, cfg_.refine};  // the per-column fields set per column
  using OddY = std::integral_constant<int, Yuyv ? 2 : 3>;         // Y's byte in the macropixel: odd and even columns
  using EvenY = std::integral_constant<int, Yuyv ? 0 : 1>;
  const auto column = [&](auto oy, const Scanline& s) {
    constexpr int OY = decltype(oy)::value, OU = Yuyv ? 1 : 0, OV = Yuyv ? 3 : 2;
    const std::uint8_t* q = st.col + static_cast<std::ptrdiff_t>(s.vTop) * stride;
    Key key = SK::key(cls, q[OY], q[OU], q[OV]);
    st.start = s.vTop;
    st.cur = SK::classOf(cls, key);
    st.refined = 0;
    int v = s.vTop + step;
    q += inc;
    const int vEnd = s.vBottom;
    samples += 1 + (v < vEnd ? (vEnd - 1 - v) / step + 1 : 0);
    // Two samples an iteration (one loop test and one branch for both), as walkAdaptiveColumn.
    for (; v + step < vEnd; v += 2 * step, q += 2 * inc) {
      const Key k0 = SK::key(cls, q[OY], q[OU], q[OV]);
      const Key k1 = SK::key(cls, q[inc + OY], q[inc + OU], q[inc + OV]);
      if (__builtin_expect((k0 != key) | (k1 != key), 0)) {
        if (k0 != key) key = keyChanged<OY, OU, OV>(st, cls, v - step, v, key, k0);
        if (k1 != key) key = keyChanged<OY, OU, OV>(st, cls, v, v + step, key, k1);
      }
    }
    if (v < vEnd) {
      const Key k = SK::key(cls, q[OY], q[OU], q[OV]);
      if (k != key) key = keyChanged<OY, OU, OV>(st, cls, v - step, v, key, k);
    }
    st.emit(vEnd, st.cur);
    samples += st.refined;
  };
  for (Scanline *s = lines_.data() + nLower_, *const e = lines_.data() + lines_.size(); s < e; ++s) {
    s->firstRun = static_cast<int>(st.out - base);
    s->runCount = 0;
    if (s->vTop >= s->vBottom) continue;
    st.col = img.data + 4 * (s->u >> 1);
    st.tag = ColumnRuns::runBits(s->u, 0, 0, 0, s->level);
    if ((s->u & 1) != 0)
      column(OddY{}, *s);
    else
      column(EvenY{}, *s);
    s->runCount = static_cast<int>(st.out - base) - s->firstRun;
  }
  samples_ += samples;
  return st.out;
}

template <class Classifier>
void ScanlineSegmenter::segment(const ImageView& img, const FieldBoundary& fb, const Classifier& cls) {
  segment(img, fb, cls, nullptr);
}

template <class Classifier>
void ScanlineSegmenter::segment(const ImageView& img, const FieldBoundary& fb, const Classifier& cls,
                                const geometry::CameraModel* camera) {
  check(img);
  setGrid(camera);
  setBounds(fb);
  if (gridOn_ && img.stride != offStride_) setRowOffsets(img.stride);
  const bool yuyv = img.format == PixelFormat::YUYV;
  if constexpr (Classifier::kFromYuv)
    if (gridOn_) {  // the adaptive grid: the lower, then the upper scanlines, each set in one call
      Run* const base = runs_.data();
      Run* const lower = yuyv ? walkLower<true>(cls, img, base) : walkLower<false>(cls, img, base);
      nRuns_ = static_cast<int>((yuyv ? walkUpper<true>(cls, img, lower) : walkUpper<false>(cls, img, lower)) - base);
      return;
    }
  for (Scanline& s : lines_) {
    s.firstRun = nRuns_;
    s.runCount = 0;
    if (s.vTop >= s.vBottom) continue;
    samples_ += gridSamples(s);
    Run* const first = runs_.data() + nRuns_;
    Run* out = first;
    if constexpr (Classifier::kFromYuv) {
      // Byte offsets of Y, U, V of this luma sample within its macropixel are template arguments, so
      // that the loop addresses them as immediates.
      const std::uint8_t* col = img.data + 4 * (s.u / 2);
      const bool odd = (s.u & 1) != 0;
      if (yuyv)
        out =
            odd ? walkColumn<2, 1, 3>(cls, col, img.stride, s, out) : walkColumn<0, 1, 3>(cls, col, img.stride, s, out);
      else
        out =
            odd ? walkColumn<3, 0, 2>(cls, col, img.stride, s, out) : walkColumn<1, 0, 2>(cls, col, img.stride, s, out);
    } else {
      (void)yuyv;
      out = walkPlain(img, cls, s, out);
    }
    s.runCount = static_cast<int>(out - first);
    nRuns_ += s.runCount;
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
