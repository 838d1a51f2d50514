// The robot view classifier's file form: what `naovi train-views` writes and `naovi detect --views`
// and the NaoVi module read. Numbers are written with 17 significant digits, so a loaded classifier
// gives the same views as the one that was saved.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "naovi/detect/robots.h"

namespace naovi::detect {

namespace {

constexpr const char* kMagic = "naokit-robot-views";
constexpr int kVersion = 1;

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, " %.17g", v);
  return buf;
}

}  // namespace

std::string RobotViewClassifier::toText() const {
  if (!trained()) throw std::logic_error("RobotViewClassifier::toText: the classifier is not trained");
  std::string s = std::string(kMagic) + " " + std::to_string(kVersion) + "\n";
  s += "# features: log aspect, density, circularity, |sin axis|, log elongation, log relArea, relWidth, relHeight\n";
  s += "features " + std::to_string(RobotFeatures::kDims) + "\n";
  s += "mean";
  for (double v : mean_) s += number(v);
  s += "\nscale";
  for (double v : scale_) s += number(v);
  s += "\n# centres in z-scored units ((feature - mean) / scale)\n";
  for (std::size_t c = 0; c < centres_.size(); ++c) {
    s += std::string("centre ") + toString(names_[c]);
    for (double v : centres_[c]) s += number(v);
    s += '\n';
  }
  return s;
}

RobotViewClassifier RobotViewClassifier::fromText(const std::string& text, const std::string& name) {
  constexpr int D = RobotFeatures::kDims;
  RobotViewClassifier c;
  std::istringstream in(text);
  std::string line;
  int no = 0;
  bool header = false, haveMean = false, haveScale = false, haveDims = false;
  auto fail = [&](const std::string& what) -> void {
    throw std::runtime_error(name + " line " + std::to_string(no) + ": " + what);
  };
  auto readVector = [&](std::istringstream& words, std::array<double, D>& out, const std::string& key) {
    std::string w;
    for (int d = 0; d < D; ++d) {
      if (!(words >> w)) fail(key + ": expected " + std::to_string(D) + " numbers, got " + std::to_string(d));
      char* end = nullptr;
      out[d] = std::strtod(w.c_str(), &end);
      if (*end != '\0' || !std::isfinite(out[d])) fail(key + ": '" + w + "' is not a finite number");
    }
    if (words >> w) fail(key + ": more than " + std::to_string(D) + " numbers");
  };
  while (std::getline(in, line)) {
    ++no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string key;
    if (!(words >> key)) continue;
    if (!header) {
      int version = 0;
      std::string rest;
      if (key != kMagic)
        fail("not a robot view model (expected '" + std::string(kMagic) + " " + std::to_string(kVersion) + "')");
      if (!(words >> version) || (words >> rest)) fail("bad version line");
      if (version != kVersion)
        fail("version " + std::to_string(version) + " (this build reads " + std::to_string(kVersion) + ")");
      header = true;
    } else if (key == "features") {
      int dims = 0;
      if (!(words >> dims) || dims != D) fail("features: this build uses " + std::to_string(D) + " features per robot");
      haveDims = true;
    } else if (key == "mean") {
      readVector(words, c.mean_, key);
      haveMean = true;
    } else if (key == "scale") {
      readVector(words, c.scale_, key);
      for (double v : c.scale_)
        if (!(v > 0)) fail("scale: every scale must be positive");
      haveScale = true;
    } else if (key == "centre") {
      std::string view;
      words >> view;
      RobotPercept::View v = RobotPercept::View::Unknown;
      for (auto k : {RobotPercept::View::Front, RobotPercept::View::Back, RobotPercept::View::Lateral})
        if (view == toString(k)) v = k;
      if (v == RobotPercept::View::Unknown) fail("centre: view '" + view + "' is not front, back or lateral");
      std::array<double, D> x{};
      readVector(words, x, key);
      c.centres_.push_back(x);
      c.names_.push_back(v);
    } else {
      fail("unknown key '" + key + "'");
    }
  }
  if (!header) throw std::runtime_error(name + ": empty file, not a robot view model");
  if (!haveDims || !haveMean || !haveScale)
    throw std::runtime_error(name + ": missing '" +
                             std::string(!haveDims   ? "features"
                                         : !haveMean ? "mean"
                                                     : "scale") +
                             "' line");
  if (c.centres_.size() < 3)
    throw std::runtime_error(name + ": " + std::to_string(c.centres_.size()) + " centres; a model has at least 3");
  return c;
}

void RobotViewClassifier::save(const std::string& path) const {
  const std::string text = toText();
  std::ofstream f(path, std::ios::binary);
  if (!f || !(f << text) || !f.flush()) throw std::runtime_error(path + ": cannot write");
}

RobotViewClassifier RobotViewClassifier::load(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot open");
  std::ostringstream s;
  s << f.rdbuf();
  return fromText(s.str(), path);
}

}  // namespace naovi::detect
