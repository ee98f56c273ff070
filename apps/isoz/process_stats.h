// Resource use of this process, for reports.
#pragma once

#include <chrono>
#include <cstdint>
#include <fstream>
#include <string>

namespace isoz::cli {

// Peak resident memory (VmHWM) in bytes, 0 where /proc is not available.
inline std::uint64_t peakMemoryBytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      std::uint64_t kb = 0;
      status >> kb;
      return kb * 1024;
    }
    std::getline(status, key);
  }
  return 0;
}

class Stopwatch {
 public:
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  void restart() { start_ = Clock::now(); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_ = Clock::now();
};

}  // namespace isoz::cli
