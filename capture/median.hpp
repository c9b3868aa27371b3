// Medians of a sample (taken by value: the copy is reordered).
#pragma once

#include <algorithm>
#include <vector>

namespace plantrec {

// The middle value; for an even count the mean of the two middle ones. Empty: undefined.
inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The value at index n/2 of the sorted sample (the upper one of an even count), in linear time.
inline double upperMedian(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The value at index (n−1)/2 of the sorted sample (the lower one of an even count): at least
// half of the values are at or above it.
inline double lowerMedian(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + long((v.size() - 1) / 2), v.end());
  return v[(v.size() - 1) / 2];
}

// The value at index ⌊q·n⌋ (at most n − 1) of the sorted sample, in linear time: q = 0.5 is
// upperMedian. Empty: undefined.
inline double quantile(std::vector<double> v, double q) {
  const size_t k = std::min(v.size() - 1, size_t(q * double(v.size())));
  std::nth_element(v.begin(), v.begin() + long(k), v.end());
  return v[k];
}

}  // namespace plantrec
