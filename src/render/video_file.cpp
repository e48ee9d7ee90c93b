#include "render/video_file.hpp"

#include <fmt/format.h>
#include <gif_lib.h>
#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <opencv2/imgproc.hpp>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "outputs/output_folder.hpp"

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

// True when the filesystem holding `file` is (nearly) full. OpenCV's FFmpeg writer drops write errors, so a
// video that does not read back is blamed on a full disk when there is no room left where it was written.
bool disk_full(const std::string& file) {
  struct statvfs st{};
  if (::statvfs(fs::path(file).parent_path().c_str(), &st) != 0) return false;
  const unsigned long long blocks = ::geteuid() == 0 ? st.f_bfree : st.f_bavail;  // root may use the reserve
  return blocks * st.f_frsize < (1ull << 20);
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

VideoFile::VideoFile(const std::string& path, const std::string& file, double fps, cv::Size size,
                     const std::vector<std::string>& codecs, std::ostream& log)
    : path_(path), temp_(file), size_(size) {
  for (const auto& c : codecs) {
    if (c.size() == 4 &&
        writer_.open(temp_, cv::CAP_FFMPEG, cv::VideoWriter::fourcc(c[0], c[1], c[2], c[3]), fps, size, true)) {
      codec_ = c;
      break;
    }
    refused_.push_back(c);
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
  if (!finished_) writer_.release();
}

void VideoFile::write(const cv::Mat& frame) {
  CV_Assert(frame.size() == size_ && frame.type() == CV_8UC3);
  writer_.write(frame);
  ++written_;
}

VideoInfo VideoFile::finish() {
  writer_.release();
  finished_ = true;
  VideoInfo info;
  try {
    info = probe_video(temp_);
  } catch (const std::exception& e) {
    if (disk_full(temp_)) throw outputs::io_error(path_, "cannot write", ENOSPC);
    throw std::runtime_error(path_ + ": the video written cannot be read back: " + e.what());
  }
  if (info.frames != written_ || info.width != size_.width || info.height != size_.height) {
    if (disk_full(temp_)) throw outputs::io_error(path_, "cannot write", ENOSPC);
    throw std::runtime_error(fmt::format("{}: read back {} frames of {}x{}, wrote {} of {}x{}", path_, info.frames,
                                         info.width, info.height, written_, size_.width, size_.height));
  }
  return info;
}

namespace {

// giflib's output callback: appends to the std::string in UserData.
int append_bytes(GifFileType* gif, const GifByteType* bytes, int n) {
  static_cast<std::string*>(gif->UserData)->append(reinterpret_cast<const char*>(bytes), static_cast<size_t>(n));
  return n;
}

}  // namespace

std::string encode_gif(const std::vector<cv::Mat>& frames, int delay_cs, const std::string& path) {
  if (frames.empty()) throw std::runtime_error(path + ": no frames for the GIF");
  std::string bytes;
  int error = 0;
  GifFileType* gif = EGifOpen(&bytes, append_bytes, &error);
  if (!gif) throw std::runtime_error(path + ": cannot encode: " + GifErrorString(error));
  auto fail = [&](const char* what) {
    const std::string reason = GifErrorString(gif->Error) ? GifErrorString(gif->Error) : "unknown error";
    int e = 0;
    EGifCloseFile(gif, &e);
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
  if (EGifCloseFile(gif, &error) == GIF_ERROR) throw std::runtime_error(path + ": GIF close failed: " + GifErrorString(error));
  return bytes;
}

}  // namespace ipbench::render
