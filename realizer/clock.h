#pragma once
// The realizer clock: seconds since a run started. `perform` and `realize` run on a virtual
// clock (no waiting, deterministic); a live character (`perform --realtime`, the server) runs on
// the wall clock, which this class keeps (a steady clock: it never jumps with the system time).

#include <chrono>

namespace anima::realizer {

class WallClock {
 public:
  WallClock() : start_(std::chrono::steady_clock::now()) {}
  // Seconds since construction (or the last restart()).
  double now_s() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  // Blocks the calling thread until the clock reads at least t_s.
  void waitUntil(double t_s) const;
  void restart() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace anima::realizer
