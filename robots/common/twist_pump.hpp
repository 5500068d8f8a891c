#pragma once
// TwistPump — the safety logic both Twist bridges share (RosTwistPublisher over ROS 1, Ros2TwistPublisher over
// DDS): a thread publishes the active (v, w) at `rate` Hz while it is non-zero; a zero once when the command
// becomes a stop, once when no fresh command came for `timeout` s (at that moment, not at the next period), and once at finish() (the graph's close(), which
// also runs on Ctrl-C/SIGTERM). process() only stores the command, so publishing never blocks the vision pipeline.
// Header-only and C++17, for the ROS 1 plugin's sake.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace gf::robots {

class TwistPump {
 public:
  using Publish = std::function<void(double v, double w)>;
  /// `tick` (optional) runs on the publishing thread before every period's message (e.g. a connection check).
  TwistPump(double rate, double timeout, Publish publish, std::function<void()> tick = {})
      : rate_(rate), timeout_(timeout), publish_(std::move(publish)), tick_(std::move(tick)) {}
  ~TwistPump() { finish(); }
  TwistPump(const TwistPump&) = delete;
  TwistPump& operator=(const TwistPump&) = delete;

  void start() { thread_ = std::thread([this] { loop(); }); }

  /// The active command (from process()).
  void command(double v, double w) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      const bool was_moving = v_ != 0 || w_ != 0;
      if (was_moving && v == 0 && w == 0) stop_pending_ = true;
      v_ = v;
      w_ = w;
      at_ = now_s();
    }
    cv_.notify_one();
  }

  /// Stops the thread and publishes a zero (idempotent: the zero goes once).
  void finish() {
    if (finished_.exchange(true)) return;
    if (thread_.joinable()) {
      {
        std::lock_guard<std::mutex> lk(mu_);
        quit_ = true;
      }
      cv_.notify_one();
      thread_.join();
    }
    send(0, 0);
  }

  long long sent() const { return sent_.load(); }

 private:
  static double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
  void send(double v, double w) {
    publish_(v, w);
    ++sent_;
  }
  void loop() {
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(1.0 / rate_));
    auto next = std::chrono::steady_clock::now();
    bool moving = false;
    for (;;) {
      double v, w;
      bool stop_now;
      {
        std::unique_lock<std::mutex> lk(mu_);
        // While moving, wake at the command's timeout too, not only at the next period: the zero goes out when
        // the timeout ends (within 0.5 s of the last command for any valid timeout), not up to a period later.
        auto wake = next;
        if (moving) {
          const auto expiry = std::chrono::steady_clock::time_point(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
              std::chrono::duration<double>(at_ + timeout_ + 1e-4)));
          if (expiry < wake) wake = expiry;
        }
        cv_.wait_until(lk, wake, [this] { return quit_ || stop_pending_; });
        if (quit_) break;
        const bool fresh = now_s() - at_ <= timeout_;
        v = fresh ? v_ : 0;
        w = fresh ? w_ : 0;
        stop_now = stop_pending_ || (moving && !fresh);
        stop_pending_ = false;
      }
      if (tick_) tick_();
      const auto now = std::chrono::steady_clock::now();
      const bool due = now >= next;  // a period's tick (else: woken by a stop or a timeout)
      if (v != 0 || w != 0) {
        if (due) send(v, w);
        moving = true;
      } else if (stop_now || moving) {
        send(0, 0);  // zero: stop
        moving = false;
      }
      if (due) {
        next += period;
        if (next < now) next = now;
      }
    }
  }

  double rate_, timeout_;
  Publish publish_;
  std::function<void()> tick_;
  std::mutex mu_;
  std::condition_variable cv_;
  double v_ = 0, w_ = 0, at_ = -1e300;
  bool stop_pending_ = false, quit_ = false;
  std::atomic<bool> finished_{false};
  std::thread thread_;
  std::atomic<long long> sent_{0};
};

}  // namespace gf::robots
