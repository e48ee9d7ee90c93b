#include "render/video_file.hpp"

#include <fmt/format.h>
#include <gif_lib.h>
#include <fcntl.h>
#include <unistd.h>

#include <opencv2/imgproc.hpp>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace ipbench::render {
namespace fs = std::filesystem;

namespace {

std::string fourcc_text(double v) {
  const auto c = static_cast<unsigned>(static_cast<long long>(v));
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char ch = static_cast<char>((c >> (8 * i)) & 0xFF);
    s += (ch >= 32 && ch < 127) ? ch : '?';
  }
  return s;
}

// A temporary name in the same folder (rename is atomic there) with the same extension (FFmpeg picks the
// container from it).
std::string temp_name(const std::string& path) {
  const fs::path p(path);
  return (p.parent_path() / fmt::format(".{}.partial-{}{}", p.stem().string(), ::getpid(), p.extension().string()))
      .string();
}

void make_parent(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error(path + ": cannot create the folder " + parent.string() + ": " + ec.message());
}

}  // namespace

std::string codec_name(const std::string& f) {
  if (f == "avc1" || f == "H264" || f == "h264" || f == "X264" || f == "x264") return "H.264";
  if (f == "mp4v" || f == "FMP4") return "MPEG-4 Part 2";
  if (f == "MJPG") return "Motion JPEG";
  if (f == "hev1" || f == "hvc1") return "H.265";
  return f;
}

VideoInfo probe_video(const std::string& path) {
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  if (!cap.isOpened()) throw std::runtime_error(path + ": OpenCV cannot open it for reading");
  VideoInfo v;
  v.frames = static_cast<int>(std::llround(cap.get(cv::CAP_PROP_FRAME_COUNT)));
  v.width = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH));
  v.height = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT));
  v.fps = cap.get(cv::CAP_PROP_FPS);
  v.fourcc = fourcc_text(cap.get(cv::CAP_PROP_FOURCC));
  return v;
}

VideoFile::VideoFile(const std::string& path, double fps, cv::Size size, const std::vector<std::string>& codecs,
                     std::ostream& log)
    : path_(path), temp_(temp_name(path)), size_(size) {
  make_parent(path_);
  {  // a folder we cannot write to would otherwise read as "no codec opened"
    const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
    if (fd < 0) throw std::runtime_error(path_ + ": cannot write " + temp_ + ": " + std::strerror(errno));
    ::close(fd);
  }
  for (const auto& c : codecs) {
    if (c.size() == 4 &&
        writer_.open(temp_, cv::CAP_FFMPEG, cv::VideoWriter::fourcc(c[0], c[1], c[2], c[3]), fps, size, true)) {
      codec_ = c;
      break;
    }
    refused_.push_back(c);
    std::error_code ec;
    fs::remove(temp_, ec);
  }
  if (codec_.empty())
    throw std::runtime_error(fmt::format(
        "{}: OpenCV's FFmpeg backend opened none of the codecs {} for a {}x{} MP4 (is OpenCV built with FFmpeg?)",
        path_, fmt::join(codecs, ", "), size.width, size.height));
  if (!refused_.empty())
    log << fmt::format("render: codec {} ({}) is not available to OpenCV's FFmpeg backend here; falling back to {} "
                       "({})\n",
                       fmt::join(refused_, ", "), codec_name(refused_.front()), codec_, codec_name(codec_));
}

VideoFile::~VideoFile() {
  if (finished_) return;
  writer_.release();
  std::error_code ec;
  fs::remove(temp_, ec);
}

void VideoFile::write(const cv::Mat& frame) {
  CV_Assert(frame.size() == size_ && frame.type() == CV_8UC3);
  writer_.write(frame);
  ++written_;
}

VideoInfo VideoFile::finish() {
  writer_.release();
  VideoInfo info;
  try {
    info = probe_video(temp_);
  } catch (const std::exception& e) {
    throw std::runtime_error(path_ + ": the video written cannot be read back: " + e.what());
  }
  if (info.frames != written_ || info.width != size_.width || info.height != size_.height)
    throw std::runtime_error(fmt::format("{}: read back {} frames of {}x{}, wrote {} of {}x{}", path_, info.frames,
                                         info.width, info.height, written_, size_.width, size_.height));
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) throw std::runtime_error(path_ + ": cannot move the finished video into place: " + ec.message());
  finished_ = true;
  return info;
}

void write_gif(const std::string& path, const std::vector<cv::Mat>& frames, int delay_cs) {
  if (frames.empty()) throw std::runtime_error(path + ": no frames for the GIF");
  make_parent(path);
  const std::string temp = temp_name(path);
  int error = 0;
  // open(2) with 0666 and the umask, like every other output (EGifOpenFileName would make it 0600).
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
  if (fd < 0) throw std::runtime_error(path + ": cannot write " + temp + ": " + std::strerror(errno));
  GifFileType* gif = EGifOpenFileHandle(fd, &error);
  if (!gif) {
    ::close(fd);
    throw std::runtime_error(path + ": cannot write: " + GifErrorString(error));
  }
  auto fail = [&](const char* what) {
    const std::string reason = GifErrorString(gif->Error) ? GifErrorString(gif->Error) : "unknown error";
    int e = 0;
    EGifCloseFile(gif, &e);
    std::error_code ec;
    fs::remove(temp, ec);
    throw std::runtime_error(fmt::format("{}: GIF {} failed: {}", path, what, reason));
  };
  const int w = frames.front().cols, h = frames.front().rows;
  EGifSetGifVersion(gif, true);
  if (EGifPutScreenDesc(gif, w, h, 8, 0, nullptr) == GIF_ERROR) fail("screen descriptor");
  // NETSCAPE2.0 application extension: loop forever.
  unsigned char loop[3] = {1, 0, 0};
  if (EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
      EGifPutExtensionBlock(gif, 11, "NETSCAPE2.0") == GIF_ERROR || EGifPutExtensionBlock(gif, 3, loop) == GIF_ERROR ||
      EGifPutExtensionTrailer(gif) == GIF_ERROR)
    fail("loop extension");
  std::vector<GifByteType> r(static_cast<size_t>(w) * h), g(r.size()), b(r.size()), index(r.size());
  for (const cv::Mat& f : frames) {
    CV_Assert(f.cols == w && f.rows == h && f.type() == CV_8UC3);
    for (int y = 0; y < h; ++y) {
      const cv::Vec3b* row = f.ptr<cv::Vec3b>(y);
      for (int x = 0; x < w; ++x) {
        const size_t i = static_cast<size_t>(y) * w + x;
        b[i] = row[x][0];
        g[i] = row[x][1];
        r[i] = row[x][2];
      }
    }
    int colours = 256;
    GifColorType palette[256] = {};
    if (GifQuantizeBuffer(w, h, &colours, r.data(), g.data(), b.data(), index.data(), palette) == GIF_ERROR)
      fail("colour quantisation");
    GraphicsControlBlock gcb{};
    gcb.DisposalMode = DISPOSE_DO_NOT;
    gcb.UserInputFlag = false;
    gcb.DelayTime = delay_cs;
    gcb.TransparentColor = NO_TRANSPARENT_COLOR;
    GifByteType ext[4];
    const size_t n = EGifGCBToExtension(&gcb, ext);
    ColorMapObject* map = GifMakeMapObject(256, palette);
    if (!map) fail("colour map");
    const bool ok = EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, static_cast<int>(n), ext) != GIF_ERROR &&
                    EGifPutImageDesc(gif, 0, 0, w, h, false, map) != GIF_ERROR &&
                    EGifPutLine(gif, index.data(), w * h) != GIF_ERROR;
    GifFreeMapObject(map);
    if (!ok) fail("frame");
  }
  if (EGifCloseFile(gif, &error) == GIF_ERROR) {
    std::error_code ec;
    fs::remove(temp, ec);
    throw std::runtime_error(path + ": GIF close failed: " + GifErrorString(error));
  }
  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) throw std::runtime_error(path + ": cannot move the GIF into place: " + ec.message());
}

}  // namespace ipbench::render
