#include "test_util.h"

#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "naovi/camera/camera.h"

namespace camtest {

std::string dataPath(const std::string& relative) {
  const char* env = std::getenv("NAOKIT_DATA_DIR");
  const std::string base = env && *env ? env : NAOKIT_SOURCE_DIR "/../shared/data";
  const std::string p = base + "/" + relative;
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) {
    ADD_FAILURE() << "recorded data missing: " << p << " (set NAOKIT_DATA_DIR to the shared data folder)";
    throw std::runtime_error("missing test data " + p);
  }
  return p;
}

std::string cameraErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const naovi::camera::CameraError& e) {
    return e.what();
  }
  return "(no CameraError)";
}

std::vector<std::uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& path, const std::uint8_t* data, std::size_t n) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot create " + path);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(n));
  if (!out) throw std::runtime_error("cannot write " + path);
}

TempDir::TempDir() {
  const char* t = std::getenv("TMPDIR");
  std::string tmpl = std::string(t && *t ? t : "/tmp") + "/naokit-camera-test-XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back(0);
  if (!::mkdtemp(buf.data())) throw std::runtime_error("mkdtemp failed for " + tmpl);
  path_ = buf.data();
}

namespace {
void removeTree(const std::string& p) {
  if (DIR* d = ::opendir(p.c_str())) {
    while (dirent* e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n == "." || n == "..") continue;
      const std::string c = p + "/" + n;
      struct stat st {};
      if (::lstat(c.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
        removeTree(c);
      else
        ::unlink(c.c_str());
    }
    ::closedir(d);
  }
  ::rmdir(p.c_str());
}
}  // namespace

TempDir::~TempDir() { removeTree(path_); }

int Csv::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  throw std::runtime_error("CSV has no column " + name);
}

double Csv::number(std::size_t row, const std::string& name) const {
  return std::stod(rows.at(row).at(static_cast<std::size_t>(column(name))));
}

Csv readCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  Csv csv;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) fields.push_back(f);
    if (first)
      csv.header = fields, first = false;
    else
      csv.rows.push_back(fields);
  }
  return csv;
}

std::vector<std::string> listDir(const std::string& path) {
  std::vector<std::string> names;
  if (DIR* d = ::opendir(path.c_str())) {
    while (dirent* e = ::readdir(d))
      if (e->d_name[0] != '.') names.emplace_back(e->d_name);
    ::closedir(d);
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace camtest
