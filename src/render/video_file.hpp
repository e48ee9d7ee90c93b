#pragma once
// Writing and reading back MP4 files with OpenCV (FFmpeg backend): codec choice with fallback, atomic output.
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace ipbench::render {

/// What a video file holds, read back with OpenCV's VideoCapture (FFmpeg backend).
struct VideoInfo {
  int frames = 0;            ///< the container's frame count
  int width = 0, height = 0;
  double fps = 0.0;
  std::string fourcc;        ///< e.g. "avc1" for H.264
};

/// Opens `path` and reads its properties; throws std::runtime_error if it cannot be opened.
VideoInfo probe_video(const std::string& path);

/// A human name of a FourCC ("avc1" -> "H.264").
std::string codec_name(const std::string& fourcc);

/// An MP4 being written: frames go to a temporary file beside `path`, which finish() checks and renames into
/// place; destroying an unfinished writer removes the temporary file. The first of `codecs` that OpenCV opens
/// is used; when it is not the first one, a line on `log` says which one was refused and which one is used.
class VideoFile {
 public:
  VideoFile(const std::string& path, double fps, cv::Size size, const std::vector<std::string>& codecs,
            std::ostream& log);
  ~VideoFile();
  VideoFile(const VideoFile&) = delete;
  VideoFile& operator=(const VideoFile&) = delete;

  void write(const cv::Mat& frame);
  /// Closes the file, reads it back (frame count and size must be what was written), renames it to the
  /// final path. Throws std::runtime_error (and removes the temporary file) when the check fails.
  VideoInfo finish();
  const std::string& codec() const { return codec_; }
  /// The codecs tried before the one used (empty when the first choice worked).
  const std::vector<std::string>& refused() const { return refused_; }

 private:
  std::string path_, temp_;
  cv::Size size_;
  cv::VideoWriter writer_;
  std::string codec_;
  std::vector<std::string> refused_;
  int written_ = 0;
  bool finished_ = false;
};

/// Writes an animated GIF (looping, `delay_cs` hundredths of a second per frame) atomically; one 256-colour
/// palette per frame (giflib's median-cut GifQuantizeBuffer). Throws std::runtime_error.
void write_gif(const std::string& path, const std::vector<cv::Mat>& frames_bgr, int delay_cs);

}  // namespace ipbench::render
