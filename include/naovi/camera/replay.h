// Replay: a Camera whose frames come from recordings, so that everything above the camera cannot tell
// a laptop replaying a log from the robot.
//
//   auto cam = naovi::camera::openReplay("../shared/data/bhuman2009/logfile.log");   // any input
//   cam->start();  ... waitFrame / release as with the robot's camera (camera.h) ...
//
// Inputs (openFrameSource picks the format from the file's first bytes, then its name):
//   - raw YUV422 files: one or more frames back to back, YUYV or UYVY; the size from ReplayOptions, or
//     from the 36-byte header of the UT Austin Villa V6 frames (int32 LE height at 0x18, width at 0x1C,
//     byte count at 0x20; pixels from byte 36), or, when neither is given, a file of exactly one frame
//     of a Nao size (1280x960, 640x480, 320x240, 160x120);
//   - PNG and JPEG files, converted to YUV422 as the robot's camera delivers it (convert.h,
//     docs/camera.md: BT.601 full range, chroma of each pixel pair's mean colour);
//   - the B-Human 2009 log (bhuman_log.h): its JPEG macropixel images, 640x240 YUYV, pixelAspect 2;
//   - a directory: its frame files (any of the above except logs) in name order;
//   - any format registered with registerFrameSourceFormat (naokit logs register themselves there).
// Damage (a cut frame, a wrong size, an unknown file in a directory) never throws once the input is
// open: the intact frames are delivered and the problem is listed in issues() with file and offset.
// An input that has no intact frame at all, or whose format is unknown, throws CameraError.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "naovi/camera/bhuman_log.h"
#include "naovi/camera/camera.h"
#include "naovi/image.h"

namespace naovi::camera {

// A problem found in an input: file, byte offset and a sentence that names both.
struct SourceIssue {
  std::string file;
  std::size_t offset = 0;
  std::string message;
};

// Random access to the frames of one recording (one camera).
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Number of intact frames.
  virtual std::size_t size() const = 0;
  // Capture time of frame i (non-decreasing in i). Inputs without times get i / frameRate_hz.
  virtual std::int64_t timestamp_us(std::size_t i) const = 0;
  // Frame i. A source whose frames lie in memory in the right layout returns a view of that memory
  // (valid while the source lives); one that decodes writes into `scratch` and returns its view.
  // Throws CameraError (file and offset) if frame i turns out to be damaged.
  virtual ImageView frame(std::size_t i, Image& scratch) = 0;
  // A name for frame i in messages (file name, or file and byte offset).
  virtual std::string frameName(std::size_t i) const = 0;
  virtual std::string describe() const = 0;
  // Problems found while opening (and reading) the input.
  virtual const std::vector<SourceIssue>& issues() const { return issues_; }
  // The camera the frames come from.
  virtual CameraId camera() const { return camera_; }

 protected:
  std::vector<SourceIssue> issues_;
  CameraId camera_ = CameraId::Top;
};

enum class ReplayMode : std::uint8_t {
  Recorded,  // frames at their recorded spacing (times ReplayOptions::speed)
  Fast,      // as fast as the caller takes them
  Stepped,   // one frame per step() call; waitFrame times out otherwise
};

struct ReplayOptions {
  ReplayMode mode = ReplayMode::Fast;
  double speed = 1.0;  // Recorded mode: 2 plays twice as fast
  bool loop = false;   // start again at frame 0 after the last frame instead of WaitStatus::End
  // Raw files: frame size and byte order (0: from the header, else a single frame of a Nao size).
  int rawWidth = 0, rawHeight = 0;
  PixelFormat rawFormat = PixelFormat::YUYV;  // files named *.uyvy are UYVY unless a format is forced here
  bool rawFormatForced = false;               // true: rawFormat wins over the file name
  float rawPixelAspect = 1.0f;                // 2 for B-Human 2009 style 640x240 frames
  // Byte order PNG and JPEG files are converted to.
  PixelFormat convertFormat = PixelFormat::YUYV;
  // Inputs without timestamps: frame i is at i / frameRate_hz.
  double frameRate_hz = 30.0;
  // Camera id given to frames of inputs that do not record one.
  CameraId camera = CameraId::Top;
  // Force a format by name ("raw", "png", "jpeg", "bhuman2009", "directory", or a registered name)
  // instead of detecting it. Empty: detect.
  std::string format;
};

// Opens any input (see the top of this file). Throws CameraError naming the path if it cannot be
// read, its format is unknown, or it holds no intact frame.
std::unique_ptr<FrameSource> openFrameSource(const std::string& path, const ReplayOptions& options = {});

// Extension point for other recording formats. `probe` gets the path and up to the first 64 bytes of
// the file (none for a directory) and says whether the format is its own; `open` opens it. Registered
// formats are probed before the built-in ones, newest first. Register from a static initialiser or
// before the first openFrameSource(); the registry is guarded by a mutex.
using SourceProbe = std::function<bool(const std::string& path, const std::uint8_t* head, std::size_t headSize)>;
using SourceOpener = std::function<std::unique_ptr<FrameSource>(const std::string& path, const ReplayOptions& options)>;
void registerFrameSourceFormat(const std::string& name, SourceProbe probe, SourceOpener open);
// The registered and built-in format names, in probing order.
std::vector<std::string> frameSourceFormats();

// The B-Human 2009 log as a frame source, with the records around each image (for tests and for
// callers that want the recorded camera pose of a frame).
class BHumanLogSource : public FrameSource {
 public:
  explicit BHumanLogSource(const std::string& path, const ReplayOptions& options = {});
  std::size_t size() const override { return images_.size(); }
  std::int64_t timestamp_us(std::size_t i) const override;
  ImageView frame(std::size_t i, Image& scratch) override;
  std::string frameName(std::size_t i) const override;
  std::string describe() const override;
  // The CameraMatrix and ImageCoordinateSystem records that follow image i in the log (isValid
  // false and zeros if the log has none for it).
  const bhuman2009::CameraMatrix& cameraMatrix(std::size_t i) const { return images_.at(i).matrix; }
  const bhuman2009::ImageCoordinateSystem& imageCoordinateSystem(std::size_t i) const { return images_.at(i).ics; }
  // Byte offset of image i's message in the log.
  std::size_t offset(std::size_t i) const { return images_.at(i).offset; }

 private:
  struct Entry {
    std::size_t offset = 0;
    std::int32_t width = 0, height = 0;
    std::uint32_t timestamp_ms = 0;
    std::vector<std::uint8_t> jpeg;
    bhuman2009::CameraMatrix matrix;
    bhuman2009::ImageCoordinateSystem ics;
  };
  std::string path_;
  std::vector<Entry> images_;
};

// A Camera over a FrameSource: up to 4 frames held at once (as the V4L2 driver's buffers), replay at
// recorded speed, as fast as possible or stepped, seek by index or time. Frame timestamps are the
// recorded ones (not the wall clock), frame.sequence is the frame's index in the source.
class ReplayCamera : public Camera {
 public:
  static constexpr int kBuffers = 4;
  explicit ReplayCamera(std::unique_ptr<FrameSource> source, ReplayOptions options = {});
  ~ReplayCamera() override;

  void start() override;
  WaitStatus waitFrame(Frame& frame, int timeout_ms) override;
  void release(Frame& frame) override;
  void setControl(Control c, int value) override;
  int getControl(Control c) override;
  CameraId camera() const override { return camera_; }
  void selectCamera(CameraId c) override;
  void stop() override;
  std::string describe() const override;

  void setMode(ReplayMode mode, double speed = 1.0);
  ReplayMode mode() const { return options_.mode; }
  // Stepped mode: lets n more frames through.
  void step(std::size_t n = 1);
  // The next frame delivered is frame i (clamped to the end). Restarts the recorded-speed clock.
  void seekIndex(std::size_t i);
  // The next frame delivered is the first one recorded at or after timestamp_us.
  void seekTime(std::int64_t timestamp_us);
  // Index of the frame the next waitFrame() delivers.
  std::size_t position() const;
  FrameSource& source() { return *source_; }
  // The source's issues plus frames skipped during replay because they turned out damaged.
  std::vector<SourceIssue> issues() const;

 private:
  struct Slot {
    Image scratch;
    bool held = false;
  };
  bool due(std::int64_t& wait_us);
  std::unique_ptr<FrameSource> source_;
  ReplayOptions options_;
  CameraId camera_;
  mutable std::mutex mutex_;  // guards the position, steps and mode (step/seek may come from another thread)
  std::condition_variable stepped_;
  Slot slots_[kBuffers];
  bool started_ = false;
  std::size_t next_ = 0;
  std::size_t steps_ = 0;
  // Recorded mode: wall-clock time (monotonic us) of the recorded time clockBase_ts_.
  bool clockSet_ = false;
  std::int64_t clockBaseWall_us_ = 0, clockBaseTs_us_ = 0;
  int controls_[16] = {};
  bool controlSet_[16] = {};
  std::vector<SourceIssue> replayIssues_;
};

// openFrameSource + ReplayCamera. Throws CameraError as openFrameSource.
std::unique_ptr<ReplayCamera> openReplay(const std::string& path, const ReplayOptions& options = {});

}  // namespace naovi::camera
