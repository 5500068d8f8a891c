#pragma once
// A one-line progress bar with rate and ETA on stderr, drawn only when stderr is a terminal.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace gf::cli {

class Progress {
 public:
  Progress(std::string what, long long total)
      : what_(std::move(what)), total_(total), tty_(isatty(STDERR_FILENO) != 0), t0_(Clock::now()) {}
  ~Progress() { done(); }
  void update(long long n) {
    if (!tty_) return;
    auto now = Clock::now();
    if ((total_ <= 0 || n < total_) && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double el = std::chrono::duration<double>(now - t0_).count();
    const double rate = el > 0 ? static_cast<double>(n) / el : 0;
    const double frac = total_ > 0 ? static_cast<double>(n) / static_cast<double>(total_) : 0;
    const int width = 30, fill = static_cast<int>(frac * width);
    std::string bar(static_cast<std::size_t>(fill), '#');
    bar.resize(width, '.');
    if (total_ <= 0) {  // unknown length (a bag, a camera): count and rate only
      std::fprintf(stderr, "\r%s %lld  %.0f/s ", what_.c_str(), n, rate);
      std::fflush(stderr);
      drawn_ = true;
      return;
    }
    const double eta = rate > 0 ? static_cast<double>(total_ - n) / rate : 0;
    std::fprintf(stderr, "\r%s [%s] %lld/%lld  %.0f/s  ETA %.0f s ", what_.c_str(), bar.c_str(), n, total_, rate, eta);
    std::fflush(stderr);
    drawn_ = true;
  }
  void done() {
    if (drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::string what_;
  long long total_;
  bool tty_, drawn_ = false;
  Clock::time_point t0_, last_;
};

}  // namespace gf::cli
