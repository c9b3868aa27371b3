// Times consecutive stages into RegistrationResult::times.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "register/registration_result.hpp"

namespace plantrec {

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
