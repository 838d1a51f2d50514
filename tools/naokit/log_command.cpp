// naokit log: inspect, extract, cut and convert naokit logs (docs/log-format.md).
//
//   naokit log info FILE [--json]
//   naokit log extract FILE --out DIR [--raw] [--stream NAME]
//   naokit log cut FILE --from T --to T --out FILE
//   naokit log convert INPUT --out FILE [--compress]
//
// Times T are seconds on the log's clock (timestamp_us / 1e6), or "+S" for S seconds after the log's
// first record. Long operations print their progress on stderr.
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli.h"
#include "naokit/log/reader.h"
#include "naokit/log/writer.h"
#include "naovi/camera/bhuman_log.h"
#include "naovi/camera/replay.h"
#include "naovi/color/debug_image.h"
#include "naovi/yuv.h"

namespace {

namespace nl = naokit::log;

const char* kUsage =
    "usage: naokit log info FILE [--json]\n"
    "       naokit log extract FILE --out DIR [--raw] [--stream NAME]\n"
    "       naokit log cut FILE --from T --to T --out FILE\n"
    "       naokit log convert INPUT --out FILE [--compress]\n"
    "T: seconds on the log's clock, or +S for S seconds after its first record.\n"
    "convert reads the B-Human 2009 log and anything naovi's replay reads (frame directories, raw\n"
    "YUV422, PNG, JPEG).\n";

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;  // "--out" -> value; flags -> ""
};

Args parse(int argc, char** argv, int first, const std::vector<std::string>& withValue) {
  Args a;
  for (int i = first; i < argc; ++i) {
    std::string s = argv[i];
    if (s.rfind("--", 0) == 0) {
      bool takes = false;
      for (const auto& w : withValue) takes |= (w == s);
      if (takes) {
        if (i + 1 >= argc) throw std::runtime_error(s + " needs a value");
        a.options[s] = argv[++i];
      } else {
        a.options[s] = "";
      }
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

class Progress {
 public:
  Progress(const char* what, std::size_t total) : what_(what), total_(total) {}
  void update(std::size_t done) {
    if (total_ < 50) return;
    const int pct = static_cast<int>(100 * done / total_);
    if (pct != last_) {
      std::fprintf(stderr, "\r%s: %d%% (%zu/%zu)", what_, pct, done, total_);
      last_ = pct;
    }
  }
  ~Progress() {
    if (last_ >= 0) std::fprintf(stderr, "\n");
  }

 private:
  const char* what_;
  std::size_t total_;
  int last_ = -1;
};

std::string jsonString(const std::string& s) { return naokit::Value(s).toString(); }
std::string seconds(std::int64_t us) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6f", static_cast<double>(us) * 1e-6);
  return b;
}

void reportDamage(const nl::LogReader& r) {
  for (const auto& d : r.damage()) std::fprintf(stderr, "warning: %s\n", d.message.c_str());
}

int info(const Args& a) {
  if (a.positional.size() != 1) throw std::runtime_error("log info needs one FILE");
  const nl::LogReader r = nl::LogReader::open(a.positional[0]);
  const bool json = a.options.count("--json") != 0;
  if (json) {
    std::printf("{\"file\": %s, \"bytes\": %llu, \"chunks\": %zu, \"records\": %zu, ", jsonString(r.name()).c_str(),
                static_cast<unsigned long long>(r.fileSize()), r.chunkCount(), r.records().size());
    std::printf("\"first_us\": %lld, \"last_us\": %lld, \"streams\": [", static_cast<long long>(r.first_us()),
                static_cast<long long>(r.last_us()));
    for (std::size_t i = 0; i < r.streams().size(); ++i) {
      const auto& s = r.streams()[i];
      std::printf(
          "%s{\"id\": %u, \"name\": %s, \"type\": \"%s\", \"camera\": %u, \"count\": %llu, \"bytes\": %llu, "
          "\"first_us\": %lld, \"last_us\": %lld}",
          i ? ", " : "", s.id, jsonString(s.name).c_str(), nl::toString(s.type), s.camera,
          static_cast<unsigned long long>(s.count), static_cast<unsigned long long>(s.bytes),
          static_cast<long long>(s.first_us), static_cast<long long>(s.last_us));
    }
    std::printf("], \"damage\": [");
    for (std::size_t i = 0; i < r.damage().size(); ++i) {
      const auto& d = r.damage()[i];
      std::printf("%s{\"offset\": %llu, \"skipped\": %llu, \"what\": %s}", i ? ", " : "",
                  static_cast<unsigned long long>(d.offset), static_cast<unsigned long long>(d.skipped),
                  jsonString(d.what).c_str());
    }
    std::printf("]}\n");
    return 0;
  }
  std::printf("%s: %llu bytes, %zu chunks, %zu records\n", r.name().c_str(),
              static_cast<unsigned long long>(r.fileSize()), r.chunkCount(), r.records().size());
  std::printf("time: %s s to %s s (%s s)\n", seconds(r.first_us()).c_str(), seconds(r.last_us()).c_str(),
              seconds(r.last_us() - r.first_us()).c_str());
  std::printf("%4s  %-28s %-15s %8s %12s  %s\n", "id", "stream", "type", "records", "bytes", "time span (s)");
  for (const auto& s : r.streams()) {
    std::string name = s.name;
    if (s.type == nl::StreamType::Frame) name += s.camera ? " (bottom)" : " (top)";
    std::printf("%4u  %-28s %-15s %8llu %12llu  %s .. %s\n", s.id, name.c_str(), nl::toString(s.type),
                static_cast<unsigned long long>(s.count), static_cast<unsigned long long>(s.bytes),
                seconds(s.first_us).c_str(), seconds(s.last_us).c_str());
  }
  if (r.damage().empty()) {
    std::printf("damage: none\n");
  } else {
    std::printf("damage: %zu region(s)\n", r.damage().size());
    for (const auto& d : r.damage()) std::printf("  %s\n", d.message.c_str());
  }
  return 0;
}

void makeDir(const std::string& d) {
  if (::mkdir(d.c_str(), 0755) != 0 && errno != EEXIST)
    throw std::runtime_error(d + ": cannot create directory: " + std::strerror(errno));
}

std::string safeName(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  return s;
}

template <std::size_t N>
void csvFloats(std::FILE* f, const std::array<float, N>& a) {
  for (float x : a) std::fprintf(f, ",%.9g", static_cast<double>(x));
}

const char* kJointNames[] = {"HeadYaw",     "HeadPitch",  "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll",
                             "LWristYaw",   "LHand",      "LHipYawPitch",   "LHipRoll",      "LHipPitch", "LKneePitch",
                             "LAnklePitch", "LAnkleRoll", "RHipYawPitch",   "RHipRoll",      "RHipPitch", "RKneePitch",
                             "RAnklePitch", "RAnkleRoll", "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll",
                             "RWristYaw",   "RHand"};

void csvHeader(std::FILE* f, nl::StreamType t) {
  std::fprintf(f, "timestamp_us");
  auto joints = [f](const char* suffix) {
    for (const char* j : kJointNames) std::fprintf(f, ",%s_%s", j, suffix);
  };
  switch (t) {
    case nl::StreamType::JointSensors:
      joints("position_rad");
      joints("stiffness");
      joints("current_A");
      joints("temperature_C");
      break;
    case nl::StreamType::JointCommands:
      joints("position_rad");
      joints("stiffness");
      break;
    case nl::StreamType::Imu:
      std::fprintf(f, ",acc_x,acc_y,acc_z,gyro_x,gyro_y,gyro_z,angle_x,angle_y,angle_z");
      break;
    case nl::StreamType::Fsr:
      std::fprintf(f,
                   ",L_FrontLeft_kg,L_FrontRight_kg,L_RearLeft_kg,L_RearRight_kg,R_FrontLeft_kg,R_FrontRight_kg,"
                   "R_RearLeft_kg,R_RearRight_kg");
      break;
    case nl::StreamType::Sonar:
      std::fprintf(f, ",left_m,right_m");
      break;
    case nl::StreamType::Touch:
      std::fprintf(f, ",mask");
      break;
    case nl::StreamType::Battery:
      std::fprintf(f, ",charge,current_A,temperature_C,status");
      break;
    case nl::StreamType::Value:
      std::fprintf(f, ",value");
      break;
    case nl::StreamType::Frame:
      std::fprintf(f, ",file,width,height,format,pixel_aspect");
      break;
  }
  std::fprintf(f, "\n");
}

std::string csvQuote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

int extract(const Args& a) {
  if (a.positional.size() != 1 || !a.options.count("--out"))
    throw std::runtime_error("log extract needs FILE and --out DIR");
  const nl::LogReader r = nl::LogReader::open(a.positional[0]);
  reportDamage(r);
  const std::string dir = a.options.at("--out");
  const bool raw = a.options.count("--raw") != 0;
  const std::string only = a.options.count("--stream") ? a.options.at("--stream") : "";
  makeDir(dir);
  std::map<std::uint16_t, std::FILE*> csv;
  std::map<std::uint16_t, std::size_t> index;
  std::vector<std::uint8_t> pixels;
  Progress progress("extract", r.records().size());
  std::size_t n = 0, frames = 0, bad = 0;
  for (const nl::Record& rec : r.records()) {
    progress.update(++n);
    const nl::StreamInfo* s = r.stream(rec.stream);
    if (!only.empty() && s->name != only) continue;
    std::FILE*& f = csv[rec.stream];
    if (!f) {
      const std::string path = dir + "/" + safeName(s->name) + ".csv";
      f = std::fopen(path.c_str(), "w");
      if (!f) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
      csvHeader(f, s->type);
    }
    const std::uint8_t* d = r.data(rec);
    try {
      std::fprintf(f, "%lld", static_cast<long long>(rec.timestamp_us));
      switch (s->type) {
        case nl::StreamType::Frame: {
          const nl::FrameHeader h = nl::decodeFrameHeader(d, rec.size);
          nl::decodeFramePixels(d, rec.size, pixels);
          char name[64];
          std::snprintf(name, sizeof name, "_%06zu_t%lld.%s", index[rec.stream]++,
                        static_cast<long long>(rec.timestamp_us), raw ? (h.pixelFormat ? "uyvy" : "yuyv") : "png");
          const std::string file = safeName(s->name) + name;
          if (raw) {
            std::ofstream o(dir + "/" + file, std::ios::binary);
            o.write(reinterpret_cast<const char*>(pixels.data()), static_cast<std::streamsize>(pixels.size()));
            if (!o) throw std::runtime_error(dir + "/" + file + ": cannot write");
          } else {
            naovi::ImageView v;
            v.data = pixels.data();
            v.width = h.width;
            v.height = h.height;
            v.stride = 2 * h.width;
            v.format = h.pixelFormat ? naovi::PixelFormat::UYVY : naovi::PixelFormat::YUYV;
            const int repeat = std::max(1, static_cast<int>(std::lround(h.pixelAspect)));
            naovi::color::RgbImage img;
            img.width = h.width;
            img.height = h.height * repeat;
            std::vector<std::uint8_t> rgb(static_cast<std::size_t>(3) * h.width * h.height);
            naovi::toRgb(v, rgb.data(), 3 * h.width);
            img.rgb.resize(static_cast<std::size_t>(3) * img.width * img.height);
            for (int y = 0; y < img.height; ++y)
              std::memcpy(&img.rgb[static_cast<std::size_t>(y) * 3 * img.width],
                          &rgb[static_cast<std::size_t>(y / repeat) * 3 * h.width],
                          static_cast<std::size_t>(3) * h.width);
            naovi::color::writePng(dir + "/" + file, img);
          }
          std::fprintf(f, ",%s,%u,%u,%s,%g", file.c_str(), h.width, h.height, h.pixelFormat ? "UYVY" : "YUYV",
                       static_cast<double>(h.pixelAspect));
          ++frames;
          break;
        }
        case nl::StreamType::JointSensors: {
          const auto j = nl::decodeJointSensors(d, rec.size);
          csvFloats(f, j.position);
          csvFloats(f, j.stiffness);
          csvFloats(f, j.current);
          csvFloats(f, j.temperature);
          break;
        }
        case nl::StreamType::JointCommands: {
          const auto j = nl::decodeJointCommands(d, rec.size);
          csvFloats(f, j.position);
          csvFloats(f, j.stiffness);
          break;
        }
        case nl::StreamType::Imu: {
          const auto m = nl::decodeImu(d, rec.size);
          csvFloats(f, m.accelerometer);
          csvFloats(f, m.gyroscope);
          csvFloats(f, m.angles);
          break;
        }
        case nl::StreamType::Fsr:
          csvFloats(f, nl::decodeFsr(d, rec.size).weight);
          break;
        case nl::StreamType::Sonar: {
          const auto m = nl::decodeSonar(d, rec.size);
          std::fprintf(f, ",%.9g,%.9g", static_cast<double>(m.left), static_cast<double>(m.right));
          break;
        }
        case nl::StreamType::Touch:
          std::fprintf(f, ",%u", nl::decodeTouch(d, rec.size).mask);
          break;
        case nl::StreamType::Battery: {
          const auto b = nl::decodeBattery(d, rec.size);
          std::fprintf(f, ",%.9g,%.9g,%.9g,%u", static_cast<double>(b.charge), static_cast<double>(b.current),
                       static_cast<double>(b.temperature), b.status);
          break;
        }
        case nl::StreamType::Value:
          std::fprintf(f, ",%s", csvQuote(nl::decodeValue(d, rec.size).toString()).c_str());
          break;
      }
      std::fprintf(f, "\n");
    } catch (const nl::LogError& e) {
      std::fprintf(f, "\n");
      std::fprintf(stderr, "warning: %s: byte %llu: %s (record skipped)\n", r.name().c_str(),
                   static_cast<unsigned long long>(rec.offset), e.what());
      ++bad;
    }
  }
  for (auto& [id, f] : csv) std::fclose(f);
  std::fprintf(stderr, "extracted %zu records (%zu frames) of %zu streams into %s%s\n", n, frames, csv.size(),
               dir.c_str(), bad ? (", " + std::to_string(bad) + " damaged records skipped").c_str() : "");
  return 0;
}

std::int64_t parseTime(const std::string& s, std::int64_t first_us, const char* what) {
  const bool rel = !s.empty() && s[0] == '+';
  char* end = nullptr;
  const double v = std::strtod(s.c_str() + (rel ? 1 : 0), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v))
    throw std::runtime_error(std::string(what) + ": not a time: '" + s + "'");
  const std::int64_t us = static_cast<std::int64_t>(std::llround(v * 1e6));
  return rel ? first_us + us : us;
}

int cut(const Args& a) {
  if (a.positional.size() != 1 || !a.options.count("--out"))
    throw std::runtime_error("log cut needs FILE, --from T, --to T and --out FILE");
  const nl::LogReader r = nl::LogReader::open(a.positional[0]);
  reportDamage(r);
  const std::int64_t from =
      a.options.count("--from") ? parseTime(a.options.at("--from"), r.first_us(), "--from") : r.first_us();
  const std::int64_t to = a.options.count("--to") ? parseTime(a.options.at("--to"), r.first_us(), "--to") : r.last_us();
  if (to < from) throw std::runtime_error("--to is before --from");
  nl::WriterOptions opt;
  opt.background = false;
  opt.fsync = nl::FsyncPolicy::Never;
  nl::LogWriter w(a.options.at("--out"), opt);
  std::map<std::uint16_t, std::uint16_t> ids;
  for (const auto& s : r.streams()) ids[s.id] = w.addStream(s.type, s.name, s.camera);
  Progress progress("cut", r.records().size());
  std::size_t n = 0, kept = 0;
  for (const nl::Record& rec : r.records()) {
    progress.update(++n);
    if (rec.timestamp_us < from || rec.timestamp_us > to) continue;
    w.writeEncoded(ids[rec.stream], rec.timestamp_us, r.data(rec), rec.size);
    ++kept;
  }
  w.close();
  std::fprintf(stderr, "kept %zu of %zu records (%s s to %s s) in %s\n", kept, r.records().size(),
               seconds(from).c_str(), seconds(to).c_str(), a.options.at("--out").c_str());
  return 0;
}

bool isBHuman2009(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  unsigned char h[9] = {};
  if (!f.read(reinterpret_cast<char*>(h), 9)) return false;
  const std::uint32_t used = h[0] | (h[1] << 8) | (h[2] << 16) | (static_cast<std::uint32_t>(h[3]) << 24);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  // int32 usedSize equal to the bytes after the 8-byte header, and a first message id 1 (ProcessBegin).
  return static_cast<std::uint64_t>(used) + 8 == static_cast<std::uint64_t>(st.st_size) && h[8] == 1;
}

int convertBHuman(const std::string& in, nl::LogWriter& w) {
  namespace bh = naovi::bhuman2009;
  bh::LogReader rd(in);
  const auto frames = w.addStream(nl::StreamType::Frame, "camera/bottom", 1);
  const auto imu = w.addStream(nl::StreamType::Imu, "imu");
  const auto fsr = w.addStream(nl::StreamType::Fsr, "fsr");
  const auto sonar = w.addStream(nl::StreamType::Sonar, "sonar");
  const auto battery = w.addStream(nl::StreamType::Battery, "battery");
  const auto joints = w.addStream(nl::StreamType::Value, "bhuman2009/JointData");
  const auto sensors = w.addStream(nl::StreamType::Value, "bhuman2009/SensorData");
  const auto matrix = w.addStream(nl::StreamType::Value, "bhuman2009/CameraMatrix");
  const auto odometry = w.addStream(nl::StreamType::Value, "bhuman2009/OdometryData");
  bh::Record rec;
  std::int64_t lastImage_us = 0, last_us = 0;
  std::size_t images = 0, n = 0;
  Progress progress("convert", rd.fileSize());
  while (rd.next(rec)) {
    progress.update(rd.position());
    ++n;
    if (auto* im = std::get_if<bh::JpegImage>(&rec.payload)) {
      lastImage_us = last_us = std::int64_t{im->timestamp_ms} * 1000;
      naovi::ImageView v = im->frame.view();
      v.timestamp_us = lastImage_us;
      v.camera = naovi::CameraId::Bottom;
      w.writeFrame(frames, v);
      ++images;
    } else if (auto* j = std::get_if<bh::JointData>(&rec.payload)) {
      last_us = std::int64_t{j->timestamp_ms} * 1000;
      std::vector<float> a(j->angles.begin(), j->angles.end());
      w.write(joints, last_us, naokit::Value(std::move(a)));
    } else if (auto* s = std::get_if<bh::SensorData>(&rec.payload)) {
      last_us = std::int64_t{s->timestamp_ms} * 1000;
      const auto& d = s->data;
      std::vector<float> all(d.begin(), d.end());
      w.write(sensors, last_us, naokit::Value(std::move(all)));
      // accX..Z are in g; the gyro values are raw ADC units, not rad/s: left NaN in the IMU stream.
      const float nan = std::nanf("");
      const float g = 9.80665f;
      w.write(imu, last_us, nl::ImuRecord{{d[3] * g, d[4] * g, d[5] * g}, {nan, nan, nan}, {d[16], d[17], nan}});
      w.write(fsr, last_us, nl::FsrRecord{{d[7], d[8], d[9], d[10], d[11], d[12], d[13], d[14]}});
      w.write(sonar, last_us, nl::SonarRecord{d[15] * 0.001f, d[15] * 0.001f});
      w.write(battery, last_us, nl::BatteryRecord{d[6], nan, nan, 0});
    } else if (auto* m = std::get_if<bh::CameraMatrix>(&rec.payload)) {
      // Row-major rotation, translation in metres, valid flag: the matrix of the image before it.
      std::vector<float> v;
      for (const auto& row : m->rotation)
        for (double x : row) v.push_back(static_cast<float>(x));
      for (double t : m->translation_mm) v.push_back(static_cast<float>(t * 0.001));
      v.push_back(m->isValid ? 1.0f : 0.0f);
      w.write(matrix, lastImage_us, naokit::Value(std::move(v)));
    } else if (auto* o = std::get_if<bh::Odometry>(&rec.payload)) {
      w.write(odometry, last_us,
              naokit::Value(std::vector<float>{static_cast<float>(o->rotation), static_cast<float>(o->x_mm * 0.001),
                                               static_cast<float>(o->y_mm * 0.001)}));
    }
  }
  for (const auto& issue : rd.issues()) std::fprintf(stderr, "warning: %s\n", issue.message.c_str());
  std::fprintf(stderr, "converted %zu B-Human 2009 records (%zu images)\n", n, images);
  return 0;
}

int convertFrames(const std::string& in, nl::LogWriter& w) {
  auto src = naovi::camera::openFrameSource(in);
  for (const auto& issue : src->issues()) std::fprintf(stderr, "warning: %s\n", issue.message.c_str());
  const std::uint8_t cam = static_cast<std::uint8_t>(src->camera());
  const auto stream = w.addStream(nl::StreamType::Frame, cam ? "camera/bottom" : "camera/top", cam);
  naovi::Image scratch;
  Progress progress("convert", src->size());
  std::size_t bad = 0;
  for (std::size_t i = 0; i < src->size(); ++i) {
    progress.update(i + 1);
    try {
      naovi::ImageView v = src->frame(i, scratch);
      v.timestamp_us = src->timestamp_us(i);
      w.writeFrame(stream, v);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "warning: %s: %s (skipped)\n", src->frameName(i).c_str(), e.what());
      ++bad;
    }
  }
  std::fprintf(stderr, "converted %zu frames of %s\n", src->size() - bad, src->describe().c_str());
  return 0;
}

int convert(const Args& a) {
  if (a.positional.size() != 1 || !a.options.count("--out"))
    throw std::runtime_error("log convert needs INPUT and --out FILE");
  nl::WriterOptions opt;
  opt.background = false;
  opt.fsync = nl::FsyncPolicy::Never;
  opt.compressFrames = a.options.count("--compress") != 0;
  const std::string& in = a.positional[0];
  nl::LogWriter w(a.options.at("--out"), opt);
  const int rc = isBHuman2009(in) ? convertBHuman(in, w) : convertFrames(in, w);
  w.close();
  return rc;
}

int logCommand(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string sub = argv[1];
  try {
    if (sub == "info") return info(parse(argc, argv, 2, {}));
    if (sub == "extract") return extract(parse(argc, argv, 2, {"--out", "--stream"}));
    if (sub == "cut") return cut(parse(argc, argv, 2, {"--from", "--to", "--out"}));
    if (sub == "convert") return convert(parse(argc, argv, 2, {"--out"}));
    std::fprintf(stderr, "naokit log: unknown subcommand '%s'\n%s", sub.c_str(), kUsage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "naokit log %s: %s\n", sub.c_str(), e.what());
    return 1;
  }
}

NAOKIT_COMMAND({"log", "inspect, extract, cut and convert naokit logs (naokit log --help)", logCommand});

}  // namespace
