// Times consecutive stages of a computation (a registration, a reconstruction) into a list of
// named stage times: what the results report as `times`.
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace plantrec {

struct StageTime {
  std::string stage;
  double seconds = 0;
};

class StageClock {
 public:
  explicit StageClock(std::vector<StageTime>& times) : times_(times), start_(std::chrono::steady_clock::now()) {}
  // Records the time since the previous lap (or construction) as `stage`; a stage timed again
  // (a loop's rounds) adds to its entry.
  void lap(const std::string& stage) {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - start_).count();
    start_ = now;
    for (auto& t : times_)
      if (t.stage == stage) {
        t.seconds += seconds;
        return;
      }
    times_.push_back({stage, seconds});
  }

 private:
  std::vector<StageTime>& times_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace plantrec
