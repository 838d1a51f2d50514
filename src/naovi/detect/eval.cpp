#include "naovi/detect/eval.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace naovi::detect {

namespace {

std::string readText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw LabelError(path + ": cannot open");
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

bool number(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return *end == '\0' && std::isfinite(out);
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  if (sep == ' ') {
    std::istringstream s(line);
    std::string w;
    while (s >> w) out.push_back(w);
    return out;
  }
  std::string cur;
  for (char c : line) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

}  // namespace

std::vector<YoloBox> parseYoloLabels(const std::string& text, const std::string& name) {
  std::vector<YoloBox> out;
  std::istringstream in(text);
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    const auto f = split(line, ' ');
    if (f.empty()) continue;
    const std::string where = name + " line " + std::to_string(no) + ": ";
    if (f.size() != 5) throw LabelError(where + "expected 5 fields (class cx cy w h), got " + std::to_string(f.size()));
    double v[5];
    for (int i = 0; i < 5; ++i)
      if (!number(f[i], v[i]))
        throw LabelError(where + "field " + std::to_string(i + 1) + " '" + f[i] + "' is not a number");
    if (v[0] < 0 || v[0] != std::floor(v[0])) throw LabelError(where + "class '" + f[0] + "' is not a class number");
    for (int i = 1; i < 5; ++i)
      if (v[i] < 0 || v[i] > 1) throw LabelError(where + "field " + std::to_string(i + 1) + " is outside [0, 1]");
    out.push_back(YoloBox{static_cast<int>(v[0]), v[1], v[2], v[3], v[4]});
  }
  return out;
}

std::vector<YoloBox> readYoloLabels(const std::string& path) { return parseYoloLabels(readText(path), path); }

LabelFixes parseLabelFixes(const std::string& text, const std::string& name) {
  LabelFixes out;
  std::istringstream in(text);
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    const auto f = split(line, ' ');
    if (f.empty()) continue;
    const std::string where = name + " line " + std::to_string(no) + ": ";
    if (f.size() < 2) throw LabelError(where + "expected an image stem and at least one FROM>TO");
    if (out.count(f[0])) throw LabelError(where + "image '" + f[0] + "' is given twice");
    std::map<int, int> map;
    for (std::size_t i = 1; i < f.size(); ++i) {
      const auto gt = f[i].find('>');
      double a = 0, b = 0;
      if (gt == std::string::npos || !number(f[i].substr(0, gt), a) || !number(f[i].substr(gt + 1), b) || a < 0 ||
          b < 0 || a != std::floor(a) || b != std::floor(b))
        throw LabelError(where + "'" + f[i] + "' is not FROM>TO with two class numbers");
      if (!map.emplace(static_cast<int>(a), static_cast<int>(b)).second)
        throw LabelError(where + "class " + f[i].substr(0, gt) + " is renamed twice");
    }
    std::map<int, int> targets;
    for (const auto& [from, to] : map) ++targets[to];
    for (const auto& [from, to] : map)
      if (targets[to] > 1 || !map.count(to))
        throw LabelError(where + "not a permutation: class " + std::to_string(to) +
                         (targets[to] > 1 ? " is the new name of two classes" : " gets labels but keeps its own"));
    out.emplace(f[0], std::move(map));
  }
  return out;
}

LabelFixes readLabelFixes(const std::string& path) { return parseLabelFixes(readText(path), path); }

bool applyLabelFixes(const LabelFixes& fixes, const std::string& stem, std::vector<YoloBox>& boxes) {
  const auto it = fixes.find(stem);
  if (it == fixes.end()) return false;
  for (auto& b : boxes) {
    const auto m = it->second.find(b.cls);
    if (m != it->second.end()) b.cls = m->second;
  }
  return true;
}

std::vector<BallLabel> parseBallLabels(const std::string& text, const std::string& name) {
  std::vector<BallLabel> out;
  std::istringstream in(text);
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const auto f = split(line, ',');
    const std::string where = name + " line " + std::to_string(no) + ": ";
    if (f.size() != 5)
      throw LabelError(where + "expected 5 fields (index,u,v,radius,kind), got " + std::to_string(f.size()));
    BallLabel l;
    double idx = 0;
    if (!number(f[0], idx) || idx < 0 || idx != std::floor(idx)) throw LabelError(where + "bad index '" + f[0] + "'");
    l.index = static_cast<int>(idx);
    if (f[4] == "none") {
      if (f[1] != "none") throw LabelError(where + "kind none needs u = none");
      out.push_back(l);
      continue;
    }
    if (f[4] != "full" && f[4] != "cut") throw LabelError(where + "kind '" + f[4] + "' is not full, cut or none");
    if (!number(f[1], l.u) || !number(f[2], l.v) || !number(f[3], l.radius) || l.radius <= 0)
      throw LabelError(where + "u, v and radius must be numbers, radius > 0");
    l.visible = true;
    l.cut = f[4] == "cut";
    out.push_back(l);
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    if (out[i].index != static_cast<int>(i))
      throw LabelError(name + ": labels must list indices 0, 1, 2, ... in order (entry " + std::to_string(i) +
                       " has index " + std::to_string(out[i].index) + ")");
  return out;
}

std::vector<BallLabel> readBallLabels(const std::string& path) { return parseBallLabels(readText(path), path); }

double ClassScore::medianError() const {
  if (centreErrors.empty()) return 0;
  std::vector<double> e = centreErrors;
  std::sort(e.begin(), e.end());
  const std::size_t n = e.size();
  return n % 2 ? e[n / 2] : 0.5 * (e[n / 2 - 1] + e[n / 2]);
}

void scoreYoloFrame(const std::vector<YoloBox>& labels, const std::vector<PointDetection>& detections, int width,
                    int height, double margin, std::map<int, ClassScore>& scores) {
  std::vector<char> usedDet(detections.size(), 0), usedLab(labels.size(), 0);
  struct Pair {
    double d;
    std::size_t l, k;
  };
  std::vector<Pair> pairs;
  for (std::size_t l = 0; l < labels.size(); ++l) {
    const YoloBox& b = labels[l];
    const double cx = b.cx * width, cy = b.cy * height, hw = b.w * width * (0.5 + margin),
                 hh = b.h * height * (0.5 + margin);
    for (std::size_t k = 0; k < detections.size(); ++k) {
      const PointDetection& d = detections[k];
      if (d.cls != b.cls) continue;
      if (std::abs(d.u - cx) <= hw && std::abs(d.v - cy) <= hh) pairs.push_back({std::hypot(d.u - cx, d.v - cy), l, k});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  for (const Pair& p : pairs) {
    if (usedLab[p.l] || usedDet[p.k]) continue;
    usedLab[p.l] = usedDet[p.k] = 1;
    ClassScore& s = scores[labels[p.l].cls];
    ++s.tp;
    s.centreErrors.push_back(p.d);
  }
  for (std::size_t l = 0; l < labels.size(); ++l)
    if (!usedLab[l]) ++scores[labels[l].cls].fn;
  for (std::size_t k = 0; k < detections.size(); ++k)
    if (!usedDet[k]) ++scores[detections[k].cls].fp;
}

void scoreBallFrame(const BallLabel& label, const std::optional<PointDetection>& detection, double pixelAspect,
                    ClassScore& score) {
  if (!label.visible) {
    if (detection) ++score.fp;
    return;
  }
  if (!detection) {
    ++score.fn;
    return;
  }
  const double du = detection->u - label.u, dv = detection->v - label.v;
  if (std::hypot(du, dv * pixelAspect) <= label.radius) {
    ++score.tp;
    score.centreErrors.push_back(std::hypot(du, dv));
  } else {
    ++score.fp;
    ++score.fn;
  }
}

}  // namespace naovi::detect
