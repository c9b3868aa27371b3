#include "capture/allocator_tuning.hpp"

#include <cstdlib>  // defines __GLIBC__ on glibc

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace plantrec {
namespace {
// glibc refuses an mmap threshold above half its largest heap (HEAP_MAX_SIZE / 2: 32 MB on
// 64-bit); larger buffers are mapped whatever it is set to.
constexpr int kMmapThresholdBytes = 32 << 20;
constexpr int kTrimThresholdBytes = 1 << 30;
}  // namespace

void keepFreedMemoryForReuse() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, kMmapThresholdBytes);
  mallopt(M_TRIM_THRESHOLD, kTrimThresholdBytes);
#endif
}

}  // namespace plantrec
