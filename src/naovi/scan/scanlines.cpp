#include "naovi/scan/scanlines.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace naovi::scan {

namespace {

int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}
void unite(std::vector<int>& parent, int a, int b) {
  a = findRoot(parent, a);
  b = findRoot(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);
}

// Joins overlapping runs of equal class of two neighbouring lines [a0, a1) and [b0, b1) (each sorted by
// start, runs touching end to end).
void joinNeighbours(const Run* runs, int a0, int a1, int b0, int b1, ClassIndex skip, std::vector<int>& parent) {
  int i = a0, j = b0;
  while (i < a1 && j < b1) {
    const Run& a = runs[i];
    const Run& b = runs[j];
    if (a.start < b.end && b.start < a.end && a.cls == b.cls && a.cls != 0 && a.cls != skip) unite(parent, i, j);
    if (a.end < b.end)
      ++i;
    else
      ++j;
  }
}

// Turns union-find roots into blobs; vertical: Run.u is a column and start/end rows, else the reverse.
int collectBlobs(const Run* runs, int nRuns, ClassIndex skip, bool vertical, int spacing, std::vector<int>& parent,
                 std::vector<int>& blobOf, std::vector<Blob>& blobs, const long* runSamples = nullptr) {
  int n = 0;
  for (int i = 0; i < nRuns; ++i) {
    const Run& r = runs[i];
    if (r.cls == 0 || r.cls == skip) {
      blobOf[i] = -1;
      continue;
    }
    const int root = findRoot(parent, i);
    int b;
    if (root == i) {
      b = n++;
      blobOf[i] = b;
      Blob& nb = blobs[b];
      nb = Blob{};
      nb.cls = r.cls;
      nb.uMin = nb.vMin = 1 << 30;
      nb.uMax = nb.vMax = -1;
    } else {
      b = blobOf[root];
      blobOf[i] = b;
    }
    Blob& bl = blobs[b];
    const int c0 = r.u, s0 = r.start, s1 = r.end - 1;
    if (vertical) {
      bl.uMin = std::min(bl.uMin, c0);
      bl.uMax = std::max(bl.uMax, c0);
      bl.vMin = std::min(bl.vMin, s0);
      bl.vMax = std::max(bl.vMax, s1);
    } else {
      bl.vMin = std::min(bl.vMin, c0);
      bl.vMax = std::max(bl.vMax, c0);
      bl.uMin = std::min(bl.uMin, s0);
      bl.uMax = std::max(bl.uMax, s1);
    }
    ++bl.runs;
    bl.samples += runSamples ? runSamples[i] : (r.end - r.start + spacing - 1) / spacing;
  }
  return n;
}

}  // namespace

void checkSegmenterSize(const ImageView& img, int width, int height, const char* who) {
  if (!img.valid())
    throw std::invalid_argument(std::string(who) + ": invalid image view (size " + std::to_string(img.width) + "x" +
                                std::to_string(img.height) + ", stride " + std::to_string(img.stride) + ")");
  if (img.width != width || img.height != height)
    throw std::invalid_argument(std::string(who) + ": image is " + std::to_string(img.width) + "x" +
                                std::to_string(img.height) + ", segmenter was made for " + std::to_string(width) + "x" +
                                std::to_string(height));
}

ScanlineSegmenter::ScanlineSegmenter(int width, int height, const ScanlineConfig& cfg)
    : cfg_(cfg), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > 32767 || height > 32767)
    throw std::invalid_argument("ScanlineSegmenter: bad image size " + std::to_string(width) + "x" +
                                std::to_string(height));
  if (cfg.lowerSpacing < 1 || cfg.upperSpacing < 1 || cfg.step < 1)
    throw std::invalid_argument("ScanlineConfig: lowerSpacing, upperSpacing and step must be >= 1 (got " +
                                std::to_string(cfg.lowerSpacing) + ", " + std::to_string(cfg.upperSpacing) + ", " +
                                std::to_string(cfg.step) + ")");
  if (cfg.fineRows < 0)
    throw std::invalid_argument("ScanlineConfig: fineRows must be >= 0 (got " + std::to_string(cfg.fineRows) + ")");
  for (int level = 0; level < 2; ++level) {
    const int sp = level == 0 ? cfg.lowerSpacing : cfg.upperSpacing;
    for (int u = sp / 2; u < width; u += sp) {
      Scanline s;
      s.u = u;
      s.level = static_cast<std::uint8_t>(level);
      lines_.push_back(s);
    }
  }
  // At most one run per sample: a scanline of `height` rows has at most height / step + 1 grid samples
  // (plus the fine rows), and with refinement at most one sample per row.
  perLine_ = cfg.refine ? static_cast<std::size_t>(height) + 2
                        : static_cast<std::size_t>(std::min(std::max(cfg.fineRows, 0), height) + height / cfg.step + 2);
  runs_.resize(lines_.size() * perLine_);
  parent_.resize(runs_.size());
  blobOf_.resize(runs_.size());
  blobs_.resize(runs_.size());
  runSamples_.resize(runs_.size());
}

long ScanlineSegmenter::samplesIn(const Scanline& s, int a, int b) const {
  a = std::max(a, s.vTop);
  b = std::min(b, s.vBottom);
  if (a >= b) return 0;
  const int f = coarseFrom(s);
  long n = 0;
  if (f > s.vTop) {  // fine part: every row of [vTop, f)
    n += std::max(0, std::min(b, f) - a);
  }
  const int lo = std::max(a, f);  // coarse part: rows f + j * step
  if (lo < b) {
    const int first = f + (lo - f + cfg_.step - 1) / cfg_.step * cfg_.step;
    if (first < b) n += (b - first + cfg_.step - 1) / cfg_.step;
  }
  return n;
}

void ScanlineSegmenter::check(const ImageView& img) const {
  checkSegmenterSize(img, width_, height_, "ScanlineSegmenter");
}

void ScanlineSegmenter::setBounds(const FieldBoundary& fb) {
  nRuns_ = 0;
  nBlobs_ = 0;
  samples_ = 0;
  truncated_ = false;
  // FieldBoundary::at and limitAt, with the line models' terms taken out of the loop (the same
  // expressions, so the same rows); the representative model through at().
  const bool found = fb.status == FieldBoundary::Status::Found;
  const bool linear = found && fb.model != FieldBoundaryConfig::Model::Representative;
  const geometry::ImageLine& line = fb.model == FieldBoundaryConfig::Model::Regression ? fb.regression : fb.ransac;
  const double l0 = line.vLeft, ld = line.vRight - line.vLeft;
  const double m0 = fb.limit.vLeft, md = fb.limit.vRight - fb.limit.vLeft;
  const double w = fb.width, h = fb.height;
  auto clampRow = [h](double v) { return std::min(std::max(v, 0.0), h); };
  for (Scanline& s : lines_) {
    const double uc = s.u + 0.5;
    const double bv = !found ? h : linear ? clampRow(l0 + ld * uc / w) : fb.at(uc);
    const int boundary = static_cast<int>(bv);
    if (s.level == 0) {
      s.vTop = boundary;
      s.vBottom = height_;
    } else {
      s.vTop = static_cast<int>(found ? std::min(clampRow(m0 + md * uc / w), bv) : h);
      s.vBottom = boundary;
    }
    s.firstRun = nRuns_;
    s.runCount = 0;
  }
}

namespace {
void scanlineBlobs(const ScanlineSegmenter& seg, ClassIndex skipClass, std::vector<int>& parent,
                   std::vector<int>& blobOf, std::vector<long>& runSamples, std::vector<Blob>& blobs, int& nBlobs) {
  const int nRuns = seg.runCount();
  const Run* runs = seg.runs();
  const auto& lines = seg.scanlines();
  for (int i = 0; i < nRuns; ++i) parent[i] = i;
  for (std::size_t k = 0; k + 1 < lines.size(); ++k) {
    const Scanline& a = lines[k];
    const Scanline& b = lines[k + 1];
    if (a.level != b.level) continue;
    joinNeighbours(runs, a.firstRun, a.firstRun + a.runCount, b.firstRun, b.firstRun + b.runCount, skipClass, parent);
  }
  for (const Scanline& s : lines)
    for (int i = s.firstRun; i < s.firstRun + s.runCount; ++i)
      runSamples[i] = seg.samplesIn(s, runs[i].start, runs[i].end);
  nBlobs = collectBlobs(runs, nRuns, skipClass, true, seg.config().step, parent, blobOf, blobs, runSamples.data());
}
}  // namespace

void ScanlineSegmenter::makeBlobs(ClassIndex skipClass) {
  scanlineBlobs(*this, skipClass, parent_, blobOf_, runSamples_, blobs_, nBlobs_);
}

void ScanlineBlobs::form(const ScanlineSegmenter& seg, ClassIndex skipClass) {
  if (parent_.size() < seg.maxRuns()) {
    parent_.resize(seg.maxRuns());
    blobOf_.resize(seg.maxRuns());
    runSamples_.resize(seg.maxRuns());
    blobs_.resize(seg.maxRuns());
  }
  scanlineBlobs(seg, skipClass, parent_, blobOf_, runSamples_, blobs_, nBlobs_);
}

RunLengthSegmenter::RunLengthSegmenter(int width, int height) : width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > 32767 || height > 32767)
    throw std::invalid_argument("RunLengthSegmenter: bad image size " + std::to_string(width) + "x" +
                                std::to_string(height));
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  runs_.resize(n);
  rowStart_.resize(static_cast<std::size_t>(height) + 1);
  parent_.resize(n);
  blobOf_.resize(n);
  blobs_.resize(n);
}

void RunLengthSegmenter::segment(const std::uint8_t* classes) {
  nRuns_ = 0;
  for (int v = 0; v < height_; ++v) {
    rowStart_[v] = nRuns_;
    const std::uint8_t* row = classes + static_cast<std::ptrdiff_t>(v) * width_;
    int start = 0;
    std::uint8_t cur = row[0];
    for (int u = 1; u < width_; ++u) {
      if (row[u] != cur) {
        runs_[nRuns_++] =
            Run{static_cast<std::int16_t>(v), static_cast<std::int16_t>(start), static_cast<std::int16_t>(u), cur, 0};
        cur = row[u];
        start = u;
      }
    }
    runs_[nRuns_++] =
        Run{static_cast<std::int16_t>(v), static_cast<std::int16_t>(start), static_cast<std::int16_t>(width_), cur, 0};
  }
  rowStart_[height_] = nRuns_;
  nBlobs_ = 0;
}

void RunLengthSegmenter::makeBlobs(ClassIndex skipClass) {
  for (int i = 0; i < nRuns_; ++i) parent_[i] = i;
  for (int v = 0; v + 1 < height_; ++v)
    joinNeighbours(runs_.data(), rowStart_[v], rowStart_[v + 1], rowStart_[v + 1], rowStart_[v + 2], skipClass,
                   parent_);
  nBlobs_ = collectBlobs(runs_.data(), nRuns_, skipClass, false, 1, parent_, blobOf_, blobs_);
}

GridSegmenter::GridSegmenter(int width, int height, int spacing) : width_(width), height_(height), spacing_(spacing) {
  if (width <= 0 || height <= 0 || width > 32767 || height > 32767 || spacing < 1)
    throw std::invalid_argument("GridSegmenter: bad image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " or spacing " + std::to_string(spacing));
  runs_.resize(static_cast<std::size_t>((height + spacing - 1) / spacing) *
               static_cast<std::size_t>((width + spacing - 1) / spacing));
}

}  // namespace naovi::scan
