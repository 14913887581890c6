// Process-wide memory policy for programs that run many cases (the CLI,
// the benchmarks): call once at the start of main.
#pragma once

namespace coscad {

// Keep freed memory for reuse. glibc malloc would hand a result's buffers
// (0.8 MB for a basic simulation) back to the kernel on free (mmap above its
// dynamic threshold, heap trimming), and the next run of a sweep, a Monte
// Carlo or --repeat would take its first-touch page faults again (about 200
// per basic run, 11 us each on the development VM: 12 % of a basic RK45 run,
// a third of an RK4 one). With this, allocations up to 32 MB (the largest
// threshold glibc accepts) come from the heap, and the heap is trimmed only
// above 512 MB free: freed memory stays with the process, for its next
// allocations, until exit. Results do not depend on it.
void keep_freed_memory();

}  // namespace coscad
