// Independent items of work spread over the threads (OpenMP, one item at a time: items differ in
// cost, a view's preprocessing or a pair's registration). Each item writes only its own slot, so
// the outcome does not depend on the threads; the work inside an item runs on its thread alone
// (nested parallel loops do not fork again).
#pragma once

#include <cstddef>
#include <exception>
#include <vector>

namespace plantrec {

// Calls work(i) for i in [0, n) and progress(done, n) in item order, one call at a time, as the
// leading items complete. The exception of the first item that threw is rethrown after the loop.
template <typename Work, typename Progress>
void parallelForEach(size_t n, const Work& work, const Progress& progress) {
  std::vector<std::exception_ptr> failed(n);
  std::vector<char> done(n, 0);
  size_t reported = 0;
#pragma omp parallel for schedule(dynamic, 1)
  for (long i = 0; i < long(n); ++i) {
    try {
      work(size_t(i));
    } catch (...) {
      failed[size_t(i)] = std::current_exception();
    }
#pragma omp critical(plantrec_parallel_for_progress)
    {
      done[size_t(i)] = 1;
      while (reported < n && done[reported]) progress(int(++reported), int(n));
    }
  }
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
}

}  // namespace plantrec
