// Helpers for the camera tests: the recorded data folder, temporary directories, files and CSVs,
// the message of a CameraError.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace camtest {

// NAOKIT_DATA_DIR (set by ctest) or ../shared/data; fails the test (ADD_FAILURE + throw) if the
// folder or the file is missing.
std::string dataPath(const std::string& relative);

// The what() of the CameraError f throws, or "(no CameraError)".
std::string cameraErrorOf(const std::function<void()>& f);

std::vector<std::uint8_t> readBytes(const std::string& path);
void writeBytes(const std::string& path, const std::uint8_t* data, std::size_t n);
inline void writeBytes(const std::string& path, const std::vector<std::uint8_t>& b) {
  writeBytes(path, b.data(), b.size());
}

// A fresh directory under $TMPDIR (or /tmp), removed with its files when this goes out of scope.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// A CSV with a header row: rows of named fields.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const;  // throws if absent
  double number(std::size_t row, const std::string& name) const;
};
Csv readCsv(const std::string& path);

// Sorted file names in a directory.
std::vector<std::string> listDir(const std::string& path);

}  // namespace camtest
