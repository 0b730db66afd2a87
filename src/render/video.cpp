#include "gecco/render/video.hpp"

#include <fmt/format.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"

namespace fs = std::filesystem;

namespace gecco::render {

void checkWritable(const fs::path& file) {
  const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error("cannot write '" + file.string() + "': folder '" + dir.string() + "' does not exist");
  if (fs::is_directory(file, ec)) throw Error("cannot write '" + file.string() + "': it is a folder");
  const bool existed = fs::exists(file, ec);
  {
    std::ofstream probe(file, std::ios::binary | std::ios::app);
    if (!probe) throw Error("cannot write '" + file.string() + "': " + std::strerror(errno));
  }
  if (!existed) fs::remove(file, ec);
}

namespace {

/// ffmpeg reading raw RGB frames from a pipe. Started without a shell, so no path needs quoting.
class Encoder {
 public:
  Encoder(const fs::path& out, int w, int h, double fps) : out_(out) {
    int fds[2];
    // Close-on-exec, so that no other child ever holds the pipe open (dup2 onto 0 clears it for ffmpeg).
    if (pipe2(fds, O_CLOEXEC) != 0) throw Error(std::string("video: pipe: ") + std::strerror(errno));
    const std::string size = fmt::format("{}x{}", w, h), rate = fmt::format("{}", fps);
    const std::string file = out.string();
    std::vector<std::string> args = {"ffmpeg", "-hide_banner", "-loglevel", "error", "-nostdin", "-y",
                                     "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size, "-r", rate, "-i", "pipe:0",
                                     "-an", "-c:v", "libx264", "-preset", "veryfast", "-crf", "26",
                                     "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", file};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_ = fork();
    if (pid_ < 0) throw Error(std::string("video: fork: ") + std::strerror(errno));
    if (pid_ == 0) {
      // -nostdin stops ffmpeg reading keys from the terminal; its frames come on fd 0 all the same.
      dup2(fds[0], 0);
      execvp("ffmpeg", argv.data());
      _exit(127);
    }
    close(fds[0]);
    fd_ = fds[1];
  }

  ~Encoder() {
    if (fd_ >= 0) close(fd_);
    if (pid_ > 0) waitpid(pid_, nullptr, 0);
  }

  /// False when ffmpeg stopped reading (it failed; finish() tells why).
  bool write(const std::uint8_t* data, std::size_t n) {
    while (n > 0) {
      const ssize_t k = ::write(fd_, data, n);
      if (k < 0) {
        if (errno == EINTR) continue;
        return false;
      }
      data += k;
      n -= static_cast<std::size_t>(k);
    }
    return true;
  }

  void finish() {
    close(fd_);
    fd_ = -1;
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
      throw Error("video '" + out_.string() + "': the ffmpeg program was not found (scripts/setup installs it)");
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      throw Error("video '" + out_.string() + "': ffmpeg failed (its message is above)");
  }

 private:
  fs::path out_;
  pid_t pid_ = -1;
  int fd_ = -1;
};

}  // namespace

VideoInfo writeVideo(SceneRenderer& r, const eval::TrialTrace& tr, const fs::path& mp4) {
  checkWritable(mp4);
  const RenderOptions& o = r.options();
  VideoInfo info{frameCount(tr, o), o.width, o.height, o.fps, 0.0};
  // A dead ffmpeg must turn into an error message, not a SIGPIPE that ends the process.
  struct sigaction ignore {}, old{};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ignore, &old);
  bool ok = true;
  try {
    Encoder enc(mp4, o.width, o.height, o.fps);
    for (int i = 0; i < info.frames && ok; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const terrain::RgbImage img = r.renderFrame(tr, i);
      info.render_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ok = enc.write(img.pixels.data(), img.pixels.size());
    }
    enc.finish();
  } catch (...) {
    sigaction(SIGPIPE, &old, nullptr);
    std::error_code ec;
    fs::remove(mp4, ec);
    throw;
  }
  sigaction(SIGPIPE, &old, nullptr);
  if (!ok) {
    std::error_code ec;
    fs::remove(mp4, ec);
    throw Error("video '" + mp4.string() + "': ffmpeg stopped reading frames");
  }
  return info;
}

VideoInfo writeFrames(SceneRenderer& r, const eval::TrialTrace& tr, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !isDirectory(dir))
    throw Error("cannot create frames folder '" + dir.string() + "'" + (ec ? ": " + ec.message() : ""));
  const RenderOptions& o = r.options();
  VideoInfo info{frameCount(tr, o), o.width, o.height, o.fps, 0.0};
  for (int i = 0; i < info.frames; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const terrain::RgbImage img = r.renderFrame(tr, i);
    info.render_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.pixels.data())), bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    const fs::path f = dir / fmt::format("frame_{:05d}.png", i);
    bool written = false;
    try {
      written = cv::imwrite(f.string(), bgr);
    } catch (const cv::Exception&) {
    }
    if (!written) throw Error("cannot write frame '" + f.string() + "'");
  }
  return info;
}

}  // namespace gecco::render
