#include "realizer/clock.h"

#include <thread>

namespace anima::realizer {

void WallClock::waitUntil(double t_s) const {
  if (!(t_s > 0.0)) return;
  std::this_thread::sleep_until(start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(t_s)));
}

}  // namespace anima::realizer
