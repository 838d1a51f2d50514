#include "naovi/render/scene.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace naovi::render {

const char* className(int cls) {
  static const char* names[kClassCount] = {"none", "green", "white", "orange", "yellow", "blue", "red", "robotblue"};
  return cls >= 0 && cls < kClassCount ? names[cls] : "?";
}

FieldDims FieldDims::fromBHumanConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open field configuration");
  std::map<std::string, double> mm;
  std::map<std::string, int> lineOf;
  std::string line;
  int lineNo = 0;
  bool inDims = false;
  while (std::getline(in, line)) {
    ++lineNo;
    const auto c = line.find("//");
    if (c != std::string::npos) line.erase(c);
    const auto h = line.find('#');
    if (h != std::string::npos) line.erase(h);
    std::istringstream ls(line);
    std::string key, value, extra;
    if (!(ls >> key)) continue;
    if (key.front() == '[') {
      inDims = key == "[dimensions]";
      continue;
    }
    if (!inDims) continue;
    if (!(ls >> value) || (ls >> extra))
      throw std::runtime_error(path + ":" + std::to_string(lineNo) + ": key '" + key +
                               "': expected one value (a number or a key, optionally negated)");
    double sign = 1;
    std::string ref = value;
    if (ref[0] == '-' && ref.size() > 1 && !std::isdigit(static_cast<unsigned char>(ref[1]))) {
      sign = -1;
      ref = ref.substr(1);
    }
    char* end = nullptr;
    const double num = std::strtod(value.c_str(), &end);
    if (end && *end == '\0' && end != value.c_str()) {
      mm[key] = num;
    } else if (mm.count(ref)) {
      mm[key] = sign * mm[ref];
    } else {
      throw std::runtime_error(path + ":" + std::to_string(lineNo) + ": key '" + key + "': value '" + value +
                               "' is neither a number nor a key defined above");
    }
    lineOf[key] = lineNo;
  }
  auto get = [&](const char* key) {
    auto it = mm.find(key);
    if (it == mm.end()) throw std::runtime_error(path + ": [dimensions] has no key '" + key + "'");
    return it->second / 1000.0;
  };
  FieldDims f;
  f.halfLength = get("xPosOpponentGroundline");
  f.halfWidth = get("yPosLeftSideline");
  f.carpetHalfLength = get("xPosOpponentFieldBorder");
  f.carpetHalfWidth = get("yPosLeftFieldBorder");
  f.penaltyAreaX = get("xPosOpponentPenaltyArea");
  f.penaltyAreaHalfWidth = get("yPosLeftPenaltyArea");
  f.goalPostX = get("xPosOpponentGoalpost");
  f.goalHalfWidth = get("yPosLeftGoal");
  f.throwInX = get("xPosThrowInPointOpponentHalf");
  f.lineWidth = get("fieldLinesWidth");
  f.goalPostRadius = get("goalPostRadius");
  f.centreCircleRadius = get("centerCircleRadius");
  f.goalHeight = get("goalHeight");
  f.ballRadius = get("ballRadius");
  if (!(f.halfLength > 0 && f.halfWidth > 0 && f.carpetHalfLength >= f.halfLength && f.carpetHalfWidth >= f.halfWidth &&
        f.lineWidth > 0 && f.goalHeight > 0 && f.ballRadius > 0))
    throw std::runtime_error(path + ": inconsistent field dimensions (line " +
                             std::to_string(lineOf["xPosOpponentGroundline"]) + " and following)");
  return f;
}

std::vector<LineSegment> fieldLineSegments(const FieldDims& f) {
  const double X = f.halfLength, Y = f.halfWidth, P = f.penaltyAreaX, PY = f.penaltyAreaHalfWidth;
  const double T = f.throwInX, m = 0.05;  // throw-in marks: 10 cm crosses, as field.cfg
  std::vector<LineSegment> s = {
      {{X, -Y}, {X, Y}},        {{X, Y}, {-X, Y}},     {{-X, Y}, {-X, -Y}},        {{-X, -Y}, {X, -Y}},  // border
      {{0, Y}, {0, -Y}},                                                                                 // centre line
      {{-X, PY}, {-P, PY}},     {{-P, PY}, {-P, -PY}}, {{-P, -PY}, {-X, -PY}},  // own penalty area
      {{X, PY}, {P, PY}},       {{P, PY}, {P, -PY}},   {{P, -PY}, {X, -PY}},    // opponent's
      {{T - m, 0}, {T + m, 0}}, {{T, -m}, {T, m}},     {{-T - m, 0}, {-T + m, 0}}, {{-T, -m}, {-T, m}},
      {{-m, 0}, {m, 0}}};
  return s;
}

}  // namespace naovi::render
