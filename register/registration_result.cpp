#include "register/registration_result.hpp"

namespace plantrec {

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::Ok: return "ok";
    case Verdict::Uncertain: return "uncertain";
    case Verdict::Failed: return "failed";
  }
  return "?";
}

double RegistrationResult::totalSeconds() const {
  double s = 0;
  for (const auto& t : times) s += t.seconds;
  return s;
}

}  // namespace plantrec
