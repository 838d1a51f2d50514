#include "naovi/camera/replay.h"

#include "naovi/camera/log_source.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "bytes.h"
#include "jpeg_codec.h"
#include "naovi/camera/convert.h"

namespace naovi::camera {

namespace {

using detail::les32;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kRawHeaderSize = 36;
constexpr std::size_t kHeadSize = 64;

std::string errnoText() { return std::strerror(errno); }

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return s;
}
std::string extension(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return lower(path.substr(dot + 1));
}
std::string baseName(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool isDirectory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// The first bytes of a file (fewer if it is shorter); throws CameraError if it cannot be opened.
std::size_t readHead(const std::string& path, std::uint8_t* head, std::size_t n, std::size_t* fileSize) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw CameraError(path + ": cannot open (" + errnoText() + ")");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw CameraError(path + ": not a regular file");
  }
  *fileSize = static_cast<std::size_t>(st.st_size);
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r = ::pread(fd, head + got, n - got, static_cast<off_t>(got));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    got += static_cast<std::size_t>(r);
  }
  ::close(fd);
  return got;
}

bool isPng(const std::uint8_t* h, std::size_t n) {
  static const std::uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return n >= 8 && std::memcmp(h, sig, 8) == 0;
}
bool isJpeg(const std::uint8_t* h, std::size_t n) { return n >= 3 && h[0] == 0xff && h[1] == 0xd8 && h[2] == 0xff; }

// The 36-byte header of the UT Austin Villa V6 frames: int32 LE height at 0x18, width at 0x1C, byte
// count at 0x20. Plausible: positive even width, positive height, both at most 8192, count = 2 w h.
bool rawHeader(const std::uint8_t* h, std::size_t n, int* width, int* height) {
  if (n < kRawHeaderSize) return false;
  const std::int32_t hh = les32(h + 0x18), ww = les32(h + 0x1C), count = les32(h + 0x20);
  if (ww <= 0 || hh <= 0 || ww > 8192 || hh > 8192 || ww % 2 != 0) return false;
  if (static_cast<std::int64_t>(count) != 2LL * ww * hh) return false;
  *width = ww;
  *height = hh;
  return true;
}

bool rawExtension(const std::string& ext) {
  return ext == "yuv" || ext == "yuyv" || ext == "uyvy" || ext == "yuv422" || ext == "raw";
}

bool bhumanHead(const std::uint8_t* h, std::size_t n) {
  if (n < 12) return false;
  const std::int32_t used = les32(h), count = les32(h + 4);
  if (used < 0 || count < 0) return false;
  const std::uint8_t id = h[8];
  const std::uint32_t size = detail::le24(h + 9);
  switch (id) {
    case 1:
    case 2:
      return size == 1;
    case 4:
      return size >= 16;
    case 5:
      return size == 180;
    case 6:
      return size == 146;
    case 7:
      return size == 20;
    case 8:
      return size == 24;
    case 17:
      return size == 100;
    case 18:
      return size == 160;
    default:
      return false;
  }
}

// A read-only mapping of a whole file; frames of raw files are views of it.
struct MappedFile {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  explicit MappedFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw CameraError(path + ": cannot open (" + errnoText() + ")");
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
      ::close(fd);
      throw CameraError(path + ": cannot stat (" + errnoText() + ")");
    }
    size = static_cast<std::size_t>(st.st_size);
    if (size > 0) {
      void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
      if (p == MAP_FAILED) {
        ::close(fd);
        throw CameraError(path + ": cannot map (" + errnoText() + ")");
      }
      data = static_cast<const std::uint8_t*>(p);
    }
    ::close(fd);
  }
  ~MappedFile() {
    if (data) ::munmap(const_cast<std::uint8_t*>(data), size);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
};

enum class Kind : std::uint8_t { RawMapped, RawFile, Png, Jpeg };

struct Entry {
  std::string file;
  Kind kind = Kind::RawFile;
  std::size_t offset = 0;  // byte offset of the pixels in the file (raw)
  int width = 0, height = 0;
  PixelFormat format = PixelFormat::YUYV;
  std::int64_t timestamp_us = 0;
  bool multi = false;  // one of several frames of its file
};

struct GuessSize {
  int w, h;
};
constexpr GuessSize kNaoSizes[] = {{1280, 960}, {640, 480}, {320, 240}, {160, 120}};

// Frames of files: one raw file (mapped), one PNG / JPEG, or a directory of those.
class FileFramesSource : public FrameSource {
 public:
  FileFramesSource(std::string description, const ReplayOptions& options)
      : description_(std::move(description)), options_(options) {
    camera_ = options.camera;
  }

  std::size_t size() const override { return entries_.size(); }
  std::int64_t timestamp_us(std::size_t i) const override { return entries_.at(i).timestamp_us; }
  std::string frameName(std::size_t i) const override {
    const Entry& e = entries_.at(i);
    if (e.kind == Kind::RawMapped || e.multi) return e.file + " (frame at byte " + std::to_string(e.offset) + ")";
    return e.file;
  }
  std::string describe() const override { return description_; }

  ImageView frame(std::size_t i, Image& scratch) override {
    const Entry& e = entries_.at(i);
    ImageView v;
    switch (e.kind) {
      case Kind::RawMapped: {
        v.data = map_->data + e.offset;
        v.width = e.width;
        v.height = e.height;
        v.stride = 2 * e.width;
        v.format = e.format;
        break;
      }
      case Kind::RawFile: {
        if (scratch.width() != e.width || scratch.height() != e.height || scratch.format() != e.format)
          scratch = Image(e.width, e.height, e.format);
        readAt(e.file, e.offset, scratch.data(), scratch.byteSize());
        v = scratch.view();
        break;
      }
      case Kind::Png: {
        try {
          const std::vector<std::uint8_t> bytes = detail::readFile(e.file);
          const detail::DecodedPng png = detail::decodePng(bytes.data(), bytes.size(), e.file);
          rgbToYuv422(png.rgb.data(), png.width, png.height, static_cast<std::size_t>(3 * png.width),
                      options_.convertFormat, scratch);
        } catch (const CameraError&) {
          throw;
        } catch (const std::exception& ex) {
          throw CameraError(ex.what());
        }
        v = scratch.view();
        break;
      }
      case Kind::Jpeg: {
        try {
          const std::vector<std::uint8_t> bytes = detail::readFile(e.file);
          const detail::DecodedJpeg info = detail::jpegInfo(bytes.data(), bytes.size(), e.file);
          if (info.components != 3 && info.components != 1)
            throw CameraError(e.file + ": JPEG with " + std::to_string(info.components) +
                              " components (expected a colour or grey image; B-Human 2009 macropixel JPEGs come "
                              "inside their log)");
          const std::size_t stride = static_cast<std::size_t>(info.width) * 3;
          rgb_.resize(stride * static_cast<std::size_t>(info.height));
          detail::DecodedJpeg d =
              detail::decodeJpeg(bytes.data(), bytes.size(), true, rgb_.data(), rgb_.size(), stride, e.file);
          if (d.components == 1) expandGrey(d.width, d.height);  // grey: spread each row to RGB in place
          rgbToYuv422(rgb_.data(), d.width, d.height, stride, options_.convertFormat, scratch);
        } catch (const CameraError&) {
          throw;
        } catch (const std::exception& ex) {
          throw CameraError(ex.what());
        }
        v = scratch.view();
        break;
      }
    }
    v.pixelAspect = (e.kind == Kind::RawMapped || e.kind == Kind::RawFile) ? options_.rawPixelAspect : 1.0f;
    v.timestamp_us = e.timestamp_us;
    v.camera = camera_;
    return v;
  }

  // Adds the frames of one raw file. `mapped`: the input is this one file (frames are views of its
  // mapping); otherwise frames are read per call. Returns false (with an issue) if it has no frame.
  void addRaw(const std::string& path, const std::uint8_t* head, std::size_t headSize, std::size_t fileSize,
              bool mapped) {
    PixelFormat fmt = options_.rawFormat;
    if (!options_.rawFormatForced && extension(path) == "uyvy") fmt = PixelFormat::UYVY;
    const std::uint8_t* data = nullptr;
    if (mapped) {
      map_ = std::make_unique<MappedFile>(path);
      data = map_->data;
      fileSize = map_->size;
    }
    int w = 0, h = 0;
    const bool header = options_.rawWidth <= 0 && rawHeader(head, headSize, &w, &h);
    const std::size_t first = entries_.size();
    if (header) {
      // Frames each with their own 36-byte header, back to back.
      std::size_t off = 0;
      std::uint8_t hdr[kRawHeaderSize];
      while (off < fileSize) {
        const std::size_t left = fileSize - off;
        if (left < kRawHeaderSize) {
          issue(path, off,
                path + ": file ends inside the 36-byte header of frame " + std::to_string(entries_.size() - first) +
                    " at byte " + std::to_string(off) + " (" + std::to_string(left) + " bytes)");
          break;
        }
        if (mapped)
          std::memcpy(hdr, data + off, kRawHeaderSize);
        else
          readAt(path, off, hdr, kRawHeaderSize);
        int fw = 0, fh = 0;
        if (!rawHeader(hdr, kRawHeaderSize, &fw, &fh)) {
          issue(path, off,
                path + ": bad raw frame header at byte " + std::to_string(off) + " (height " +
                    std::to_string(les32(hdr + 0x18)) + ", width " + std::to_string(les32(hdr + 0x1C)) +
                    ", byte count " + std::to_string(les32(hdr + 0x20)) + "); the rest of the file is skipped");
          break;
        }
        const std::size_t bytes = static_cast<std::size_t>(2 * fw) * static_cast<std::size_t>(fh);
        if (left - kRawHeaderSize < bytes) {
          issue(path, off + kRawHeaderSize,
                path + ": file ends inside frame " + std::to_string(entries_.size() - first) + " at byte " +
                    std::to_string(off + kRawHeaderSize) + " (" + std::to_string(left - kRawHeaderSize) + " of " +
                    std::to_string(bytes) + " pixel bytes of a " + std::to_string(fw) + "x" + std::to_string(fh) +
                    " frame)");
          break;
        }
        push(path, mapped, off + kRawHeaderSize, fw, fh, fmt);
        off += kRawHeaderSize + bytes;
      }
    } else {
      w = options_.rawWidth;
      h = options_.rawHeight;
      if (w <= 0 || h <= 0) {
        for (const GuessSize& g : kNaoSizes)
          if (fileSize == static_cast<std::size_t>(2 * g.w * g.h)) w = g.w, h = g.h;
        if (w <= 0) {
          issue(path, 0,
                path + ": raw YUV422 file of " + std::to_string(fileSize) +
                    " bytes without a header, and no frame size given (set rawWidth and rawHeight; only a single "
                    "frame of 1280x960, 640x480, 320x240 or 160x120 is recognised by its size)");
          return;
        }
      } else if (w % 2 != 0 || h <= 0) {
        issue(path, 0,
              path + ": raw frame size " + std::to_string(w) + "x" + std::to_string(h) +
                  " is not valid (the width of YUV422 frames is even)");
        return;
      }
      const std::size_t bytes = static_cast<std::size_t>(2 * w) * static_cast<std::size_t>(h);
      const std::size_t n = fileSize / bytes;
      for (std::size_t k = 0; k < n; ++k) push(path, mapped, k * bytes, w, h, fmt);
      if (fileSize % bytes != 0)
        issue(path, n * bytes,
              path + ": file ends inside frame " + std::to_string(n) + " at byte " + std::to_string(n * bytes) + " (" +
                  std::to_string(fileSize - n * bytes) + " of " + std::to_string(bytes) + " bytes of a " +
                  std::to_string(w) + "x" + std::to_string(h) + " frame)");
    }
    if (entries_.size() - first > 1)
      for (std::size_t k = first; k < entries_.size(); ++k) entries_[k].multi = true;
  }

  void addImage(const std::string& path, Kind kind) {
    Entry e;
    e.file = path;
    e.kind = kind;
    entries_.push_back(e);
  }

  void issue(const std::string& file, std::size_t offset, const std::string& message) {
    issues_.push_back(SourceIssue{file, offset, message});
  }

  // Frame times: from names like frame_007_t486749.yuyv (milliseconds after "_t") when every file of
  // a directory has one, else i / frameRate_hz.
  void assignTimes(bool fromNames) {
    std::vector<std::int64_t> named;
    if (fromNames) {
      for (const Entry& e : entries_) {
        const std::string name = baseName(e.file);
        const std::size_t t = name.rfind("_t");
        const std::size_t dot = name.find('.', t == std::string::npos ? 0 : t);
        if (t == std::string::npos || dot == std::string::npos || dot == t + 2) break;
        std::int64_t ms = 0;
        bool digits = true;
        for (std::size_t k = t + 2; k < dot; ++k) {
          if (name[k] < '0' || name[k] > '9')
            digits = false;
          else
            ms = ms * 10 + (name[k] - '0');
        }
        if (!digits || (!named.empty() && ms * 1000 < named.back())) break;
        named.push_back(ms * 1000);
      }
    }
    const bool useNames = fromNames && named.size() == entries_.size() && !entries_.empty();
    const double rate = options_.frameRate_hz > 0 ? options_.frameRate_hz : 30.0;
    for (std::size_t i = 0; i < entries_.size(); ++i)
      entries_[i].timestamp_us = useNames ? named[i] : static_cast<std::int64_t>(static_cast<double>(i) * 1e6 / rate);
  }

 private:
  void push(const std::string& path, bool mapped, std::size_t offset, int w, int h, PixelFormat fmt) {
    Entry e;
    e.file = path;
    e.kind = mapped ? Kind::RawMapped : Kind::RawFile;
    e.offset = offset;
    e.width = w;
    e.height = h;
    e.format = fmt;
    entries_.push_back(e);
  }

  void expandGrey(int w, int h) {
    // decodeJpeg wrote grey rows 3 * w apart (the stride); widen each row from its end.
    for (int row = h - 1; row >= 0; --row) {
      std::uint8_t* r = rgb_.data() + static_cast<std::size_t>(row) * 3 * static_cast<std::size_t>(w);
      for (int x = w - 1; x >= 0; --x) r[3 * x] = r[3 * x + 1] = r[3 * x + 2] = r[x];
    }
  }

  static void readAt(const std::string& path, std::size_t offset, std::uint8_t* out, std::size_t n) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw CameraError(path + ": cannot open (" + errnoText() + ")");
    std::size_t got = 0;
    while (got < n) {
      const ssize_t r = ::pread(fd, out + got, n - got, static_cast<off_t>(offset + got));
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) break;
      got += static_cast<std::size_t>(r);
    }
    ::close(fd);
    if (got != n)
      throw CameraError(path + ": file ends at byte " + std::to_string(offset + got) + " inside a frame of " +
                        std::to_string(n) + " bytes starting at byte " + std::to_string(offset) +
                        " (changed since it was opened?)");
  }

  std::string description_;
  ReplayOptions options_;
  std::vector<Entry> entries_;
  std::unique_ptr<MappedFile> map_;
  std::vector<std::uint8_t> rgb_;
};

struct Format {
  std::string name;
  SourceProbe probe;
  SourceOpener open;
};

std::mutex& registryMutex() {
  static std::mutex m;
  return m;
}
std::vector<Format>& registry() {  // registered formats, newest last
  static std::vector<Format> r;
  return r;
}

const char* const kBuiltinFormats[] = {"directory", "naokit-log", "bhuman2009", "png", "jpeg", "raw"};

std::string hexHead(const std::uint8_t* h, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < std::min<std::size_t>(n, 8); ++i) {
    if (i) s += ' ';
    s += digits[h[i] >> 4];
    s += digits[h[i] & 15];
  }
  return s;
}

std::unique_ptr<FrameSource> openDirectory(const std::string& path, const ReplayOptions& options) {
  DIR* d = ::opendir(path.c_str());
  if (!d) throw CameraError(path + ": cannot open directory (" + errnoText() + ")");
  std::vector<std::string> names;
  for (;;) {
    errno = 0;
    dirent* e = ::readdir(d);
    if (!e) {
      const int err = errno;
      ::closedir(d);
      if (err != 0) throw CameraError(path + ": cannot read directory (" + std::strerror(err) + ")");
      break;
    }
    const std::string n = e->d_name;
    if (n == "." || n == "..") continue;
    names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  auto src = std::make_unique<FileFramesSource>(path + " (directory of frames)", options);
  for (const std::string& n : names) {
    const std::string file = path + "/" + n;
    if (isDirectory(file)) {
      src->issue(file, 0, file + ": subdirectory skipped (directories of frames are not searched recursively)");
      continue;
    }
    std::uint8_t head[kHeadSize];
    std::size_t fileSize = 0, got = 0;
    try {
      got = readHead(file, head, sizeof head, &fileSize);
    } catch (const CameraError& e) {
      src->issue(file, 0, std::string(e.what()) + "; skipped");
      continue;
    }
    int w = 0, h = 0;
    if (isPng(head, got))
      src->addImage(file, Kind::Png);
    else if (isJpeg(head, got))
      src->addImage(file, Kind::Jpeg);
    else if (rawExtension(extension(file)) || (options.rawWidth <= 0 && rawHeader(head, got, &w, &h)))
      src->addRaw(file, head, got, fileSize, false);
    else
      src->issue(file, 0,
                 file + ": not a frame file (not PNG, JPEG or raw YUV422 by name or header; first bytes " +
                     hexHead(head, got) + "); skipped");
  }
  src->assignTimes(true);
  return src;
}

std::unique_ptr<FrameSource> openBuiltin(const std::string& name, const std::string& path, const std::uint8_t* head,
                                         std::size_t got, std::size_t fileSize, const ReplayOptions& options) {
  if (name == "directory") return openDirectory(path, options);
  if (name == "bhuman2009") return std::make_unique<BHumanLogSource>(path, options);
  if (name == "naokit-log") return openNaokitLog(path, options);
  auto src = std::make_unique<FileFramesSource>(path, options);
  if (name == "png" || name == "jpeg") {
    // Decode once now so that a bad single file fails at open, naming the file.
    src->addImage(path, name == "png" ? Kind::Png : Kind::Jpeg);
    Image probe;
    src->frame(0, probe);
  } else {
    src->addRaw(path, head, got, fileSize, true);
  }
  src->assignTimes(false);
  return src;
}

bool builtinProbe(const std::string& name, const std::string& path, const std::uint8_t* head, std::size_t got,
                  const ReplayOptions& options) {
  int w = 0, h = 0;
  if (name == "bhuman2009") return bhumanHead(head, got);
  if (name == "naokit-log") return isNaokitLog(head, got);
  if (name == "png") return isPng(head, got);
  if (name == "jpeg") return isJpeg(head, got);
  if (name == "raw") return rawExtension(extension(path)) || options.rawWidth > 0 || rawHeader(head, got, &w, &h);
  return false;
}

}  // namespace

void registerFrameSourceFormat(const std::string& name, SourceProbe probe, SourceOpener open) {
  if (name.empty() || !open) throw std::invalid_argument("registerFrameSourceFormat: a name and an opener are needed");
  std::lock_guard<std::mutex> lock(registryMutex());
  auto& r = registry();
  r.erase(std::remove_if(r.begin(), r.end(), [&](const Format& f) { return f.name == name; }), r.end());
  r.push_back(Format{name, std::move(probe), std::move(open)});
}

std::vector<std::string> frameSourceFormats() {
  std::vector<std::string> names;
  {
    std::lock_guard<std::mutex> lock(registryMutex());
    for (auto it = registry().rbegin(); it != registry().rend(); ++it) names.push_back(it->name);
  }
  for (const char* b : kBuiltinFormats) names.emplace_back(b);
  return names;
}

std::unique_ptr<FrameSource> openFrameSource(const std::string& path, const ReplayOptions& options) {
  const bool dir = isDirectory(path);
  std::uint8_t head[kHeadSize];
  std::size_t got = 0, fileSize = 0;
  if (!dir) got = readHead(path, head, sizeof head, &fileSize);
  std::vector<Format> formats;
  {
    std::lock_guard<std::mutex> lock(registryMutex());
    formats.assign(registry().rbegin(), registry().rend());
  }
  std::unique_ptr<FrameSource> src;
  if (!options.format.empty()) {
    for (const Format& f : formats)
      if (f.name == options.format) src = f.open(path, options);
    if (!src) {
      bool builtin = false;
      for (const char* b : kBuiltinFormats) builtin = builtin || options.format == b;
      if (!builtin) throw CameraError(path + ": unknown replay format '" + options.format + "'");
      if (dir != (options.format == "directory"))
        throw CameraError(path + (dir ? ": is a directory, not a '" : ": is a file, not a '") + options.format + "'");
      src = openBuiltin(options.format, path, head, got, fileSize, options);
    }
  } else {
    for (const Format& f : formats)
      if (!f.probe || f.probe(path, dir ? nullptr : head, got)) {
        src = f.open(path, options);
        if (src) break;
      }
    if (!src) {
      if (dir) {
        src = openDirectory(path, options);
      } else {
        for (const char* b : kBuiltinFormats)
          if (builtinProbe(b, path, head, got, options)) {
            src = openBuiltin(b, path, head, got, fileSize, options);
            break;
          }
      }
    }
    if (!src)
      throw CameraError(path + ": unknown input format (" + std::to_string(fileSize) + " bytes, first bytes " +
                        hexHead(head, got) +
                        "): not a directory, B-Human 2009 log, PNG, JPEG, raw YUV422 file (.yuv, .yuyv, .uyvy, "
                        ".yuv422, .raw, or with a 36-byte header) or a registered format");
  }
  if (src->size() == 0) {
    std::string why;
    for (const SourceIssue& i : src->issues()) why += "\n  " + i.message;
    throw CameraError(path + ": no intact frame" + (why.empty() ? std::string(" (empty)") : why));
  }
  return src;
}

// ---------------------------------------------------------------------------------------------
// BHumanLogSource

BHumanLogSource::BHumanLogSource(const std::string& path, const ReplayOptions&) : path_(path) {
  camera_ = CameraId::Bottom;  // the 2009 log holds the lower camera's images
  bhuman2009::ReadOptions ro;
  ro.decodeImages = false;
  ro.keepJpeg = true;
  std::unique_ptr<bhuman2009::LogReader> reader;
  try {
    reader = std::make_unique<bhuman2009::LogReader>(path, ro);
  } catch (const std::exception& e) {
    throw CameraError(e.what());
  }
  bhuman2009::Record r;
  bool matrixSeen = false, icsSeen = false;
  while (reader->next(r)) {
    if (auto* img = std::get_if<bhuman2009::JpegImage>(&r.payload)) {
      Entry e;
      e.offset = r.offset;
      e.width = img->width;
      e.height = img->height;
      e.timestamp_ms = img->timestamp_ms;
      e.jpeg = std::move(img->jpeg);
      images_.push_back(std::move(e));
      matrixSeen = icsSeen = false;
    } else if (auto* m = std::get_if<bhuman2009::CameraMatrix>(&r.payload)) {
      if (!images_.empty() && !matrixSeen) images_.back().matrix = *m, matrixSeen = true;
    } else if (auto* s = std::get_if<bhuman2009::ImageCoordinateSystem>(&r.payload)) {
      if (!images_.empty() && !icsSeen) images_.back().ics = *s, icsSeen = true;
    }
  }
  for (const bhuman2009::Issue& i : reader->issues()) issues_.push_back(SourceIssue{path, i.offset, i.message});
}

std::int64_t BHumanLogSource::timestamp_us(std::size_t i) const {
  return static_cast<std::int64_t>(images_.at(i).timestamp_ms) * 1000;
}

ImageView BHumanLogSource::frame(std::size_t i, Image& scratch) {
  const Entry& e = images_.at(i);
  try {
    bhuman2009::decodeJpegImage(e.jpeg.data(), e.jpeg.size(), e.width, e.height, frameName(i), scratch);
  } catch (const std::exception& ex) {
    throw CameraError(ex.what());
  }
  scratch.timestamp_us = timestamp_us(i);
  scratch.camera = camera_;
  return scratch.view();
}

std::string BHumanLogSource::frameName(std::size_t i) const {
  return path_ + " (image " + std::to_string(i) + " at byte " + std::to_string(images_.at(i).offset) + ")";
}

std::string BHumanLogSource::describe() const {
  return path_ + " (B-Human 2009 log, " + std::to_string(images_.size()) + " images)";
}

// ---------------------------------------------------------------------------------------------
// ReplayCamera

ReplayCamera::ReplayCamera(std::unique_ptr<FrameSource> source, ReplayOptions options)
    : source_(std::move(source)), options_(std::move(options)) {
  if (!source_) throw CameraError("ReplayCamera: no frame source");
  camera_ = source_->camera();
  if (!(options_.speed > 0)) options_.speed = 1.0;
}

ReplayCamera::~ReplayCamera() = default;

void ReplayCamera::start() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!started_) clockSet_ = false;
  started_ = true;
}

void ReplayCamera::stop() {
  std::lock_guard<std::mutex> lock(mutex_);
  started_ = false;
  for (Slot& s : slots_) s.held = false;
  stepped_.notify_all();
}

std::string ReplayCamera::describe() const { return "replay of " + source_->describe(); }

std::size_t ReplayCamera::position() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return next_;
}

void ReplayCamera::setMode(ReplayMode mode, double speed) {
  std::lock_guard<std::mutex> lock(mutex_);
  options_.mode = mode;
  options_.speed = speed > 0 ? speed : 1.0;
  clockSet_ = false;
  stepped_.notify_all();
}

void ReplayCamera::step(std::size_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  steps_ += n;
  stepped_.notify_all();
}

void ReplayCamera::seekIndex(std::size_t i) {
  std::lock_guard<std::mutex> lock(mutex_);
  next_ = std::min(i, source_->size());
  clockSet_ = false;
  stepped_.notify_all();
}

void ReplayCamera::seekTime(std::int64_t t) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t lo = 0, hi = source_->size();
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (source_->timestamp_us(mid) < t)
      lo = mid + 1;
    else
      hi = mid;
  }
  next_ = lo;
  clockSet_ = false;
  stepped_.notify_all();
}

std::vector<SourceIssue> ReplayCamera::issues() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<SourceIssue> all = source_->issues();
  all.insert(all.end(), replayIssues_.begin(), replayIssues_.end());
  return all;
}

WaitStatus ReplayCamera::waitFrame(Frame& frame, int timeout_ms) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!started_) throw CameraError(describe() + ": waitFrame() before start()");
  if (frame.held()) throw CameraError(describe() + ": waitFrame() into a frame that still holds a buffer");
  int slot = -1;
  for (int s = 0; s < kBuffers && slot < 0; ++s)
    if (!slots_[s].held) slot = s;
  if (slot < 0)
    throw CameraError(describe() + ": all " + std::to_string(kBuffers) + " buffers are held; release a frame first");
  const bool forever = timeout_ms < 0;
  const Clock::time_point deadline = Clock::now() + std::chrono::milliseconds(forever ? 0 : timeout_ms);
  for (;;) {
    if (!started_) return WaitStatus::Timeout;  // stopped by another thread while waiting
    if (next_ >= source_->size()) {
      if (!options_.loop || source_->size() == 0) return WaitStatus::End;
      next_ = 0;
      clockSet_ = false;
    }
    if (options_.mode == ReplayMode::Stepped) {
      if (steps_ == 0) {
        if (forever)
          stepped_.wait(lock);
        else if (stepped_.wait_until(lock, deadline) == std::cv_status::timeout && steps_ == 0)
          return WaitStatus::Timeout;
        continue;  // the state may have changed (seek, stop, mode)
      }
    } else if (options_.mode == ReplayMode::Recorded) {
      const Clock::time_point now = Clock::now();
      const std::int64_t ts = source_->timestamp_us(next_);
      if (!clockSet_) {
        clockSet_ = true;
        clockBaseWall_us_ = std::chrono::duration_cast<std::chrono::microseconds>(now.time_since_epoch()).count();
        clockBaseTs_us_ = ts;
      }
      const auto dueUs =
          clockBaseWall_us_ + static_cast<std::int64_t>(static_cast<double>(ts - clockBaseTs_us_) / options_.speed);
      const Clock::time_point due{std::chrono::microseconds(dueUs)};
      if (due > now) {
        if (!forever && deadline < due) {
          stepped_.wait_until(lock, deadline);
          if (Clock::now() >= deadline) return WaitStatus::Timeout;
        } else {
          stepped_.wait_until(lock, due);
        }
        continue;
      }
    }
    const std::size_t i = next_++;
    if (options_.mode == ReplayMode::Stepped) --steps_;
    ImageView view;
    try {
      view = source_->frame(i, slots_[slot].scratch);
    } catch (const std::exception& e) {
      replayIssues_.push_back(SourceIssue{source_->frameName(i), 0, std::string(e.what()) + "; frame skipped"});
      continue;
    }
    view.timestamp_us = source_->timestamp_us(i);
    slots_[slot].held = true;
    frame.image = view;
    frame.buffer = static_cast<std::uint32_t>(slot);
    frame.sequence = i;
    frame.dropped = 0;
    frame.owner = this;
    return WaitStatus::Frame;
  }
}

void ReplayCamera::release(Frame& frame) {
  if (!frame.held()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (frame.owner != this) throw CameraError(describe() + ": release() of a frame from another camera");
  if (frame.buffer >= kBuffers || !slots_[frame.buffer].held) {
    if (!started_) {  // stop() already took the buffers back
      frame = Frame{};
      return;
    }
    throw CameraError(describe() + ": release() of buffer " + std::to_string(frame.buffer) + " that is not held");
  }
  slots_[frame.buffer].held = false;
  frame = Frame{};
}

void ReplayCamera::setControl(Control c, int value) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto k = static_cast<std::size_t>(c);
  controls_[k] = value;
  controlSet_[k] = true;
}

int ReplayCamera::getControl(Control c) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto k = static_cast<std::size_t>(c);
  if (!controlSet_[k])
    throw CameraError(describe() + ": control " + toString(c) + " was never set (a recording has no live controls)");
  return controls_[k];
}

void ReplayCamera::selectCamera(CameraId c) {
  if (c != camera_)
    throw CameraError(describe() + ": holds only the " + naovi::toString(camera_) + " camera, cannot select the " +
                      naovi::toString(c) + " one");
}

std::unique_ptr<ReplayCamera> openReplay(const std::string& path, const ReplayOptions& options) {
  return std::make_unique<ReplayCamera>(openFrameSource(path, options), options);
}

}  // namespace naovi::camera
