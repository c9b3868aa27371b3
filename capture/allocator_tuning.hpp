// glibc's allocator set up for what plantrec does: buffers of megabytes (images, clouds,
// neighbour indices, meshes) allocated and freed over and over, on a few threads.
#pragma once

namespace plantrec {

// Keeps freed memory in the process for the next buffer instead of handing it back to the
// kernel at once: allocations up to 32 MB come from the heap (not each from a fresh mmap), and
// the heap is trimmed only past 1 GiB free. Every fresh page costs a fault on first touch, and
// on these virtual machines faults were 7-15 % of a reconstruction's profile. Measured: `plantrec
// reconstruct` of a 24-view sugarcane (2 cores), 7.5 -> 6.4 s, minor page faults 300k -> 136k,
// peak memory 530 -> 673 MB. Call first thing in main(); a no-op off glibc.
void keepFreedMemoryForReuse();

}  // namespace plantrec
