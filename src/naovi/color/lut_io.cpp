// LUT files (docs/lut-format.md) and B-Human's coltable.c64.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "naovi/color/lut.h"

namespace naovi::color {

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LutError(path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> splitWords(const std::string& line) {
  std::vector<std::string> w;
  std::istringstream ss(line);
  std::string s;
  while (ss >> s) w.push_back(s);
  return w;
}

struct Ctx {
  const std::string& name;
  int line;
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw LutError(name + ":" + std::to_string(line) + ": field '" + field + "': " + what);
  }
};

int parseInt(const Ctx& c, const std::string& field, const std::string& s, int lo, int hi) {
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos)
    c.fail(field, "'" + s + "' is not a non-negative integer");
  const int v = std::stoi(s);
  if (v < lo || v > hi) c.fail(field, "value " + s + " outside " + std::to_string(lo) + ".." + std::to_string(hi));
  return v;
}

int hexDigit(char ch) {
  if (ch >= '0' && ch <= '9') return ch - '0';
  if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
  if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
  return -1;
}

Rgb parseColour(const Ctx& c, const std::string& s) {
  if (s.size() != 7 || s[0] != '#') c.fail("colour", "'" + s + "' is not #rrggbb");
  int v[6];
  for (int i = 0; i < 6; ++i)
    if ((v[i] = hexDigit(s[1 + i])) < 0) c.fail("colour", "'" + s + "' is not #rrggbb");
  return {static_cast<std::uint8_t>(v[0] * 16 + v[1]), static_cast<std::uint8_t>(v[2] * 16 + v[3]),
          static_cast<std::uint8_t>(v[4] * 16 + v[5])};
}

int parseChannel(const Ctx& c, const std::string& s) {
  if (s == "Y" || s == "y") return 0;
  if (s == "U" || s == "u") return 1;
  if (s == "V" || s == "v") return 2;
  c.fail("channel", "'" + s + "' is not Y, U or V");
}

std::string colourText(Rgb c) {
  char b[8];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", c.r, c.g, c.b);
  return b;
}

constexpr int kVersion = 1;

}  // namespace

std::unique_ptr<Classifier> parseLut(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  std::string raw;
  int lineNo = 0;
  LutKind kind = LutKind::Bits;
  bool haveHeader = false;
  std::vector<ColorClass> classes;
  std::vector<std::string> priorityNames;
  int priorityLine = 0;
  struct Pending {
    int line;
    int cls;
    int channel;
    std::array<bool, 256> on;
  };
  std::vector<Pending> bitsLines;
  std::vector<std::uint8_t> cells;
  bool classesClosed = false;  // once ranges or cells start, no more classes
  auto classOf = [&](const Ctx& c, const std::string& s) {
    for (std::size_t i = 0; i < classes.size(); ++i)
      if (classes[i].name == s) return static_cast<int>(i) + 1;
    c.fail("class", "unknown class '" + s + "' (declare it with a 'class' line first)");
  };
  while (std::getline(in, raw)) {
    ++lineNo;
    const Ctx c{name, lineNo};
    const std::size_t hash = raw.find('#');
    // '#' starts a comment unless it is a colour (directly followed by a hex digit after a space).
    std::string line = raw;
    for (std::size_t pos = hash; pos != std::string::npos; pos = line.find('#', pos + 1)) {
      const bool colour = pos > 0 && line[pos - 1] == ' ' && pos + 1 < line.size() && hexDigit(line[pos + 1]) >= 0 &&
                          line.compare(0, 6, "class ") == 0;
      if (!colour) {
        line = line.substr(0, pos);
        break;
      }
    }
    const auto w = splitWords(line);
    if (w.empty()) continue;
    if (!haveHeader) {
      if (w[0] != "naokit-lut") c.fail("header", "expected 'naokit-lut <version> <kind>', got '" + w[0] + "'");
      if (w.size() != 3) c.fail("header", "expected 'naokit-lut <version> <kind>'");
      const int version = parseInt(c, "version", w[1], 0, 1000000);
      if (version != kVersion)
        c.fail("version",
               "version " + w[1] + " is not supported (this build reads version " + std::to_string(kVersion) + ")");
      if (w[2] == "bits")
        kind = LutKind::Bits;
      else if (w[2] == "cube64")
        kind = LutKind::Cube64;
      else
        c.fail("kind", "'" + w[2] + "' is not 'bits' or 'cube64'");
      haveHeader = true;
      continue;
    }
    const std::string& key = w[0];
    if (key == "class") {
      if (classesClosed) c.fail("class", "class lines must come before ranges, bits and cells");
      if (w.size() != 3) c.fail("class", "expected 'class <name> <#rrggbb>'");
      for (const auto& k : classes)
        if (k.name == w[1]) c.fail("class", "class '" + w[1] + "' declared twice");
      if (classes.size() >= static_cast<std::size_t>(kMaxClasses))
        c.fail("class", "more than " + std::to_string(kMaxClasses) + " classes");
      classes.push_back({w[1], parseColour(c, w[2])});
    } else if (key == "priority") {
      if (kind != LutKind::Bits) c.fail("priority", "only a 'bits' LUT has a priority order");
      if (!priorityNames.empty()) c.fail("priority", "given twice");
      priorityNames.assign(w.begin() + 1, w.end());
      priorityLine = lineNo;
      for (const auto& p : priorityNames) classOf(c, p);
      if (priorityNames.size() != classes.size())
        c.fail("priority", "lists " + std::to_string(priorityNames.size()) + " classes, the LUT has " +
                               std::to_string(classes.size()));
    } else if (key == "range" || key == "bits") {
      if (kind != LutKind::Bits) c.fail(key, "'" + key + "' lines belong in a 'bits' LUT");
      classesClosed = true;
      if (w.size() < 4) c.fail(key, "expected '" + key + " <class> <Y|U|V> ...'");
      Pending p{lineNo, classOf(c, w[1]), parseChannel(c, w[2]), {}};
      if (key == "range") {
        for (std::size_t i = 3; i < w.size(); ++i) {
          const std::string& r = w[i];
          const std::size_t dash = r.find('-');
          int lo, hi;
          if (dash == std::string::npos) {
            lo = hi = parseInt(c, "range", r, 0, 255);
          } else {
            lo = parseInt(c, "range", r.substr(0, dash), 0, 255);
            hi = parseInt(c, "range", r.substr(dash + 1), 0, 255);
          }
          if (lo > hi) c.fail("range", "'" + r + "': lower end above upper end");
          for (int v = lo; v <= hi; ++v) p.on[v] = true;
        }
      } else {
        if (w.size() != 4 || w[3].size() != 64) c.fail("bits", "expected 64 hex digits (256 bits)");
        for (int k = 0; k < 64; ++k) {
          const int d = hexDigit(w[3][k]);
          if (d < 0) c.fail("bits", std::string("'") + w[3][k] + "' at digit " + std::to_string(k + 1) + " is not hex");
          for (int j = 0; j < 4; ++j) p.on[4 * k + j] = (d >> j) & 1;
        }
      }
      bitsLines.push_back(p);
    } else if (key == "cells") {
      if (kind != LutKind::Cube64) c.fail("cells", "'cells' lines belong in a 'cube64' LUT");
      classesClosed = true;
      if (classes.empty()) c.fail("cells", "no classes declared before the cells");
      for (std::size_t i = 1; i < w.size(); ++i) {
        const std::size_t colon = w[i].find(':');
        if (colon == std::string::npos) c.fail("cells", "'" + w[i] + "' is not <count>:<class index>");
        const int count = parseInt(c, "cells", w[i].substr(0, colon), 1, static_cast<int>(CubeLut::kCells));
        const int idx = parseInt(c, "cells", w[i].substr(colon + 1), 0, static_cast<int>(classes.size()));
        if (cells.size() + static_cast<std::size_t>(count) > CubeLut::kCells)
          c.fail("cells", "runs go past 262144 cells");
        cells.insert(cells.end(), static_cast<std::size_t>(count), static_cast<std::uint8_t>(idx));
      }
    } else if (key == "centroid") {
      // Calibration centroids (loadCentroids reads them); checked there.
      classesClosed = true;
    } else {
      c.fail(key, "unknown key '" + key + "'");
    }
  }
  const Ctx end{name, lineNo};
  if (!haveHeader) end.fail("header", "empty file (expected 'naokit-lut <version> <kind>')");
  if (classes.empty()) end.fail("class", "no classes declared");
  if (kind == LutKind::Bits) {
    std::vector<int> prio;
    for (const auto& p : priorityNames)
      for (std::size_t i = 0; i < classes.size(); ++i)
        if (classes[i].name == p) prio.push_back(static_cast<int>(i) + 1);
    std::unique_ptr<BitLut> lut;
    try {
      lut = std::make_unique<BitLut>(classes, prio);
    } catch (const LutError& e) {
      Ctx{name, priorityLine ? priorityLine : lineNo}.fail("priority", e.what());
    }
    for (const auto& p : bitsLines) {
      auto& t = lut->table(p.channel);
      const std::uint8_t bit = static_cast<std::uint8_t>(1u << (p.cls - 1));
      for (int v = 0; v < 256; ++v)
        if (p.on[v]) t[v] = static_cast<std::uint8_t>(t[v] | bit);
    }
    lut->tablesChanged();
    return lut;
  }
  if (cells.size() != CubeLut::kCells)
    end.fail("cells", "the runs cover " + std::to_string(cells.size()) + " cells, need 262144");
  auto lut = std::make_unique<CubeLut>(classes);
  lut->setCells(std::move(cells));
  return lut;
}

std::unique_ptr<Classifier> loadLut(const std::string& path) { return parseLut(readFile(path), path); }

BitLut loadBitLut(const std::string& path) {
  auto l = loadLut(path);
  auto* b = dynamic_cast<BitLut*>(l.get());
  if (!b) throw LutError(path + ":1: field 'kind': expected a 'bits' LUT, the file holds a 'cube64' one");
  return std::move(*b);
}

CubeLut loadCubeLut(const std::string& path) {
  auto l = loadLut(path);
  auto* c = dynamic_cast<CubeLut*>(l.get());
  if (!c) throw LutError(path + ":1: field 'kind': expected a 'cube64' LUT, the file holds a 'bits' one");
  return std::move(*c);
}

namespace {
void writeHeader(std::ostringstream& o, const char* kind, const Classifier& lut, const std::string& comment) {
  o << "naokit-lut " << kVersion << " " << kind << "\n";
  if (!comment.empty()) {
    std::istringstream cs(comment);
    std::string l;
    while (std::getline(cs, l)) o << "# " << l << "\n";
  }
  for (const auto& c : lut.classes()) o << "class " << c.name << " " << colourText(c.display) << "\n";
}
void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw LutError(path + ": cannot open for writing");
  out << text;
  if (!out.flush()) throw LutError(path + ": write failed");
}
}  // namespace

std::string formatLut(const BitLut& lut, const std::string& comment) {
  std::ostringstream o;
  writeHeader(o, "bits", lut, comment);
  bool identity = true;
  for (std::size_t i = 0; i < lut.priorityOrder().size(); ++i)
    identity = identity && lut.priorityOrder()[i] == static_cast<int>(i) + 1;
  if (!identity) {
    o << "priority";
    for (int p : lut.priorityOrder()) o << " " << lut.classes()[p - 1].name;
    o << "\n";
  }
  static const char* kCh[3] = {"Y", "U", "V"};
  for (int k = 1; k <= lut.classCount(); ++k) {
    const std::uint8_t bit = static_cast<std::uint8_t>(1u << (k - 1));
    for (int ch = 0; ch < 3; ++ch) {
      const auto& t = lut.table(ch);
      std::vector<std::pair<int, int>> runs;
      for (int v = 0; v < 256; ++v) {
        if (!(t[v] & bit)) continue;
        if (!runs.empty() && runs.back().second == v - 1)
          runs.back().second = v;
        else
          runs.push_back({v, v});
      }
      if (runs.empty()) continue;
      const std::string& nm = lut.classes()[k - 1].name;
      if (runs.size() <= 8) {
        o << "range " << nm << " " << kCh[ch];
        for (auto [a, b] : runs) {
          o << " " << a;
          if (b != a) o << "-" << b;
        }
        o << "\n";
      } else {
        o << "bits " << nm << " " << kCh[ch] << " ";
        for (int d = 0; d < 64; ++d) {
          int x = 0;
          for (int j = 0; j < 4; ++j)
            if (t[4 * d + j] & bit) x |= 1 << j;
          o << "0123456789abcdef"[x];
        }
        o << "\n";
      }
    }
  }
  return o.str();
}

std::string formatLut(const CubeLut& lut, const std::string& comment) {
  std::ostringstream o;
  writeHeader(o, "cube64", lut, comment);
  const auto& c = lut.cells();
  std::size_t i = 0;
  int onLine = 0;
  while (i < c.size()) {
    std::size_t j = i;
    while (j < c.size() && c[j] == c[i]) ++j;
    if (onLine == 0) o << "cells";
    o << " " << (j - i) << ":" << static_cast<int>(c[i]);
    if (++onLine == 16) {
      o << "\n";
      onLine = 0;
    }
    i = j;
  }
  if (onLine) o << "\n";
  return o.str();
}

void saveLut(const BitLut& lut, const std::string& path, const std::string& comment) {
  writeFile(path, formatLut(lut, comment));
}
void saveLut(const CubeLut& lut, const std::string& path, const std::string& comment) {
  writeFile(path, formatLut(lut, comment));
}

// ---- B-Human coltable.c64 ----------------------------------------------------------------------

CubeLut parseBHumanColTable(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  // B-Human 2009 class numbers -> 2009 default class indices (green 1, white 2, orange 3, yellow 4,
  // blue 5, red 6, robotblue 7); 6 (black) has no class here.
  static const std::uint8_t kMap[9] = {0, 3, 4, 5, 2, 1, 0, 6, 7};
  std::vector<std::uint8_t> cells(CubeLut::kCells, 0);
  std::size_t pos = 0, off = 0;
  while (off < bytes.size()) {
    // The file ends with a 4-byte zero length (no class byte) after the last run.
    if (pos == CubeLut::kCells && bytes.size() - off == 4 && bytes[off] == 0 && bytes[off + 1] == 0 &&
        bytes[off + 2] == 0 && bytes[off + 3] == 0)
      break;
    if (bytes.size() - off < 5)
      throw LutError(name + ": byte offset " + std::to_string(off) + ": truncated run (" +
                     std::to_string(bytes.size() - off) + " bytes left, a run is 5)");
    const std::uint32_t len =
        static_cast<std::uint32_t>(bytes[off]) | (static_cast<std::uint32_t>(bytes[off + 1]) << 8) |
        (static_cast<std::uint32_t>(bytes[off + 2]) << 16) | (static_cast<std::uint32_t>(bytes[off + 3]) << 24);
    const std::uint8_t cls = bytes[off + 4];
    if (cls > 8)
      throw LutError(name + ": byte offset " + std::to_string(off + 4) + ": unknown class " + std::to_string(cls));
    // The run writes pos..pos+len (inclusive; the last entry is overwritten by the next run).
    if (pos + len > CubeLut::kCells)
      throw LutError(name + ": byte offset " + std::to_string(off) + ": run of " + std::to_string(len) + " at cell " +
                     std::to_string(pos) + " goes past 262144 cells");
    const std::size_t last = std::min<std::size_t>(pos + len, CubeLut::kCells - 1);
    for (std::size_t k = pos; k <= last; ++k) cells[k] = kMap[cls];
    pos += len;
    off += 5;
  }
  if (pos != CubeLut::kCells)
    throw LutError(name + ": byte offset " + std::to_string(off) + ": the runs cover " + std::to_string(pos) +
                   " cells, need 262144");
  CubeLut lut(defaultClasses2009());
  lut.setCells(std::move(cells));
  return lut;
}

CubeLut importBHumanColTable(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LutError(path + ": cannot open");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parseBHumanColTable(bytes, path);
}

}  // namespace naovi::color
