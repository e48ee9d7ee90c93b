#include "render/render.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include "outputs/writers.hpp"
#include "engine/work_pool.hpp"

namespace ipbench::render {
namespace fs = std::filesystem;

namespace {

int default_jobs(int jobs) {
  if (jobs > 0) return jobs;
  const unsigned n = std::thread::hardware_concurrency();
  return n ? static_cast<int>(n) : 2;
}

}  // namespace

WrittenVideo write_video(const VideoPlan& plan, const std::string& path, std::ostream& log,
                         std::vector<cv::Mat>* preview, int preview_every) {
  outputs::OutputFile out(path);
  WrittenVideo w = write_video(plan, out, log, preview, preview_every);
  out.commit();
  return w;
}

WrittenVideo write_video(const VideoPlan& plan, outputs::OutputFile& output, std::ostream& log,
                         std::vector<cv::Mat>* preview, int preview_every) {
  const auto start = std::chrono::steady_clock::now();
  const int n = plan.frame_count();
  const int workers = std::clamp(default_jobs(plan.options().jobs), 1, std::max(n, 1));
  VideoFile file(output.final_path(), output.temp_path(), plan.options().fps, plan.frame_size(),
                 plan.options().codecs, log);
  WrittenVideo out;
  out.codec = file.codec();
  out.refused = file.refused();
  out.workers = workers;

  // Frame k is painted into slot k % R by whichever worker claimed it, and encoded in order by this thread;
  // a worker waits for its slot while the frame R before it is not yet encoded.
  const int R = 2 * workers + 1;
  std::vector<cv::Mat> slots;
  for (int i = 0; i < R; ++i) slots.emplace_back(plan.frame_size(), CV_8UC3);
  std::vector<int> slot_frame(R, -1);
  std::mutex mu;
  std::condition_variable ready, freed;
  int encoded = 0;
  bool stop = false;
  std::string error;
  std::atomic<int> next{0};
  auto worker = [&](int id) {
    try {
      FramePainter painter(plan);  // its OSMesa context is current on this thread only
      if (id == 0) {
        std::lock_guard<std::mutex> l(mu);
        out.gl_renderer = painter.renderer().gl_renderer();
        out.gl_version = painter.renderer().gl_version();
      }
      for (;;) {
        const int k = next.fetch_add(1);
        if (k >= n) return;
        {
          std::unique_lock<std::mutex> l(mu);
          freed.wait(l, [&] { return stop || k < encoded + R; });
          if (stop) return;
        }
        painter.paint(k, slots[k % R]);
        {
          std::lock_guard<std::mutex> l(mu);
          slot_frame[k % R] = k;
        }
        ready.notify_all();
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> l(mu);
      if (error.empty()) error = e.what();
      stop = true;
      ready.notify_all();
      freed.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < workers; ++j) pool.emplace_back(worker, j);
  auto halt = [&] {
    {
      std::lock_guard<std::mutex> l(mu);
      stop = true;
    }
    freed.notify_all();
    for (auto& t : pool) t.join();
  };

  const bool tty = ::isatty(STDERR_FILENO);
  int last_reported = 0;
  try {
    for (int k = 0; k < n; ++k) {
      {
        std::unique_lock<std::mutex> l(mu);
        ready.wait(l, [&] { return stop || slot_frame[k % R] == k; });
        if (stop) break;
      }
      const cv::Mat& frame = slots[k % R];
      file.write(frame);
      if (preview && k % preview_every == 0) {
        const int pw = plan.options().preview_width_px;
        cv::Mat small;
        if (frame.cols > pw) {
          const int ph = std::max(2, static_cast<int>(std::lround(static_cast<double>(frame.rows) * pw / frame.cols)));
          cv::resize(frame, small, {pw, ph}, 0, 0, cv::INTER_AREA);
        } else {
          small = frame.clone();
        }
        preview->push_back(small);
      }
      {
        std::lock_guard<std::mutex> l(mu);
        slot_frame[k % R] = -1;
        encoded = k + 1;
      }
      freed.notify_all();
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (tty) {
        const int width = 40, filled = width * (k + 1) / n;
        log << fmt::format("\r[{}{}] {}/{} frames, {:.0f} s", std::string(filled, '#'), std::string(width - filled, ' '),
                           k + 1, n, secs)
            << std::flush;
      } else if ((k + 1) * 10 / n > last_reported * 10 / n) {
        log << fmt::format("progress: {}/{} frames, {:.0f} s\n", k + 1, n, secs) << std::flush;
        last_reported = k + 1;
      }
    }
  } catch (...) {
    halt();
    throw;
  }
  halt();
  if (tty) log << "\n";
  if (!error.empty()) throw RenderError(error);
  out.info = file.finish();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace ipbench::render
