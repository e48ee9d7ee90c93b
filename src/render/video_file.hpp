#pragma once
// Writing and reading back MP4 files with OpenCV (FFmpeg backend): codec choice with fallback; the file is an
// outputs::OutputFile's temporary name, renamed into place by its owner.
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

/// An MP4 being written: frames go to `file` (a temporary name beside the final `path`, which messages name),
/// which finish() closes and checks. The first of `codecs` that OpenCV opens is used; when it is not the first
/// one, a line on `log` says which one was refused and which one is used.
class VideoFile {
 public:
  VideoFile(const std::string& path, const std::string& file, double fps, cv::Size size,
            const std::vector<std::string>& codecs, std::ostream& log);
  ~VideoFile();
  VideoFile(const VideoFile&) = delete;
  VideoFile& operator=(const VideoFile&) = delete;

  void write(const cv::Mat& frame);
  /// Closes the file and reads it back (frame count and size must be what was written). Throws IoError naming
  /// the final path when the disk filled up, std::runtime_error when the check fails otherwise.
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

/// An animated GIF in memory (looping, `delay_cs` hundredths of a second per frame), one 256-colour palette per
/// frame (giflib's median-cut GifQuantizeBuffer); the caller writes the bytes, so a full disk is an IoError.
/// Throws std::runtime_error naming `shown` when encoding fails.
std::string encode_gif(const std::vector<cv::Mat>& frames_bgr, int delay_cs, const std::string& shown);

}  // namespace ipbench::render
