// The NAO's simulation speed against real time, on one core: standing, a 16-step walk, a half turn, sit and
// stand, each measured as simulated seconds per CPU second of this thread (the machine is shared: CPU time, not
// wall time). Physics at 500 Hz with 50 solver iterations, control (gait, IK, feedback) at 100 Hz: the settings
// NaoBullet uses. Also the cost of one rendered robot-video frame (480 x 360).
//   nao_bench            every motion;   nao_bench --quick   what CI runs (shorter stand)
// Target: simulation >= 5x real time.
#include <ctime>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_util.hpp"
#include "nao_view.hpp"

namespace nao = gf::robots::nao;

namespace {

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Figure {
  std::string what;
  double simulated, cpu;
};

Figure run(const std::string& what, const std::vector<std::pair<std::string, int>>& motions, double stand_s) {
  nao::NaoRobot robot(nao::builtin_model());
  const double c0 = cpu_now();
  robot.advance_to(stand_s);
  for (const auto& [m, steps] : motions) {
    robot.request(m, steps);
    robot.settle(60);
  }
  const double cpu = cpu_now() - c0;
  if (robot.status().fallen) std::printf("  (%s: the robot fell: %s)\n", what.c_str(), robot.status().fall_reason.c_str());
  return {what, robot.time(), cpu};
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> rest;
  const bool quick = gf::bench::take_quick(argc, argv, rest);
  std::printf("NaoBullet simulation on one core: physics 500 Hz (50 solver iterations, 26 motors, 27 colliders), control 100 Hz\n");
  std::vector<Figure> figs;
  figs.push_back(run("stand", {}, quick ? 10 : 60));
  figs.push_back(run("walk_forward(16)", {{"walk_forward", 16}}, 0.5));
  figs.push_back(run("turn_back", {{"turn_back", 0}}, 0.5));
  if (!quick) figs.push_back(run("sit_down + stand_up", {{"sit_down", 0}, {"stand_up", 0}}, 0.5));
  double sim = 0, cpu = 0;
  for (const auto& f : figs) {
    std::printf("  %-22s %6.1f s simulated in %6.2f s CPU: %5.1fx real time\n", f.what.c_str(), f.simulated, f.cpu, f.simulated / f.cpu);
    sim += f.simulated;
    cpu += f.cpu;
  }
  std::printf("NaoBullet real-time factor: %.1fx (target >= 5x)\n", sim / cpu);
  // One robot-video frame.
  nao::NaoRobot robot(nao::builtin_model());
  robot.advance_to(0.5);
  const int n = quick ? 20 : 200;
  const double c0 = cpu_now();
  for (int i = 0; i < n; ++i) {
    cv::Mat img = nao::render_frame(robot, {480, 360}, nao::follow_camera(robot.status()));
    if (img.empty()) return 1;
  }
  std::printf("robot video frame (480x360): %.2f ms CPU\n", (cpu_now() - c0) / n * 1e3);
  return 0;
}
