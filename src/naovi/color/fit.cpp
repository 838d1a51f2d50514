// Fitting the 3x256 bit tables to a 64^3 table: one box per class (docs/calibration.md).
#include <algorithm>
#include <numeric>

#include "naovi/color/lut.h"

namespace naovi::color {

namespace {
struct Box {
  int y0 = 0, y1 = -1, u0 = 0, u1 = -1, v0 = 0, v1 = -1;
  double score = 0;
};

Box bestBox(const CubeLut& cube, int cls, const FitOptions& opt, const std::vector<char>& taken) {
  constexpr int N = CubeLut::kSide;
  const auto& cells = cube.cells();
  const bool weighted = !opt.weights.empty();
  std::vector<double> s(CubeLut::kCells);
  int ua = N, ub = -1, va = N, vb = -1;
  for (int y = 0; y < N; ++y)
    for (int u = 0; u < N; ++u)
      for (int v = 0; v < N; ++v) {
        const std::size_t i = (static_cast<std::size_t>(y) << 12) | (static_cast<std::size_t>(u) << 6) | v;
        const double w = taken[i] ? 0.0 : (weighted ? opt.weights[i] : 1.0);
        if (cells[i] == cls) {
          s[i] = w;
          if (w > 0) {
            ua = std::min(ua, u), ub = std::max(ub, u);
            va = std::min(va, v), vb = std::max(vb, v);
          }
        } else {
          s[i] = -opt.penalty * w;
        }
      }
  Box best;
  if (ub < 0) return best;  // the class has no (weighted) cell: empty box
  best.score = -1;
  std::vector<double> a(static_cast<std::size_t>(N) * N), b(N);
  for (int u0 = ua; u0 <= ub; ++u0) {
    std::fill(a.begin(), a.end(), 0.0);  // a[y * N + v] = sum over u0..u1 of s[y][u][v]
    for (int u1 = u0; u1 <= ub; ++u1) {
      for (int y = 0; y < N; ++y)
        for (int v = va; v <= vb; ++v) a[y * N + v] += s[(static_cast<std::size_t>(y) << 12) | (u1 << 6) | v];
      for (int v0 = va; v0 <= vb; ++v0) {
        std::fill(b.begin(), b.end(), 0.0);
        for (int v1 = v0; v1 <= vb; ++v1) {
          // Kadane over y of the column sums of the (u0..u1, v0..v1) rectangle.
          double run = 0;
          int start = 0;
          for (int y = 0; y < N; ++y) {
            b[y] += a[y * N + v1];
            if (run <= 0) {
              run = b[y];
              start = y;
            } else {
              run += b[y];
            }
            if (run > best.score) best = {start, y, u0, u1, v0, v1, run};
          }
        }
      }
    }
  }
  if (best.score <= 0) best = Box{};
  return best;
}
}  // namespace

BitLut fitBitLut(const CubeLut& cube, const FitOptions& options) {
  if (!options.weights.empty() && options.weights.size() != CubeLut::kCells)
    throw std::invalid_argument("fitBitLut: weights must have 262144 entries or none");
  const int n = cube.classCount();
  std::vector<Box> boxes(n + 1);
  std::vector<double> size(n + 1, 0);
  std::vector<char> taken(CubeLut::kCells, 0);
  for (int k = 1; k <= n; ++k) {
    boxes[k] = bestBox(cube, k, options, taken);
    const Box& b = boxes[k];
    size[k] = static_cast<double>(b.y1 - b.y0 + 1) * (b.u1 - b.u0 + 1) * (b.v1 - b.v0 + 1);
  }
  // Where boxes overlap, the smaller box (the more specific class) wins.
  std::vector<int> prio(n);
  std::iota(prio.begin(), prio.end(), 1);
  std::stable_sort(prio.begin(), prio.end(), [&](int a, int b) { return size[a] < size[b]; });
  // Refit in that order: a cell inside a box that comes earlier is that box's class whatever this
  // box says, so it neither gains nor costs this class anything (the fit above counted it).
  for (int k : prio) {
    boxes[k] = bestBox(cube, k, options, taken);
    const Box& b = boxes[k];
    for (int y = b.y0; y <= b.y1; ++y)
      for (int u = b.u0; u <= b.u1; ++u)
        for (int v = b.v0; v <= b.v1; ++v) taken[(static_cast<std::size_t>(y) << 12) | (u << 6) | v] = 1;
  }
  BitLut lut(cube.classes(), prio);
  for (int k = 1; k <= n; ++k) {
    const Box& b = boxes[k];
    if (b.y1 < b.y0) continue;
    lut.setBox(k, 4 * b.y0, 4 * b.y1 + 3, 4 * b.u0, 4 * b.u1 + 3, 4 * b.v0, 4 * b.v1 + 3);
  }
  return lut;
}

}  // namespace naovi::color
