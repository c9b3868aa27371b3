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
  // Records the time since the previous lap (or construction) as `stage`.
  void lap(const std::string& stage) {
    const auto now = std::chrono::steady_clock::now();
    times_.push_back({stage, std::chrono::duration<double>(now - start_).count()});
    start_ = now;
  }

 private:
  std::vector<StageTime>& times_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace plantrec
