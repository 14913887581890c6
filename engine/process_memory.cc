#include "engine/process_memory.h"

#include <malloc.h>

namespace coscad {

void keep_freed_memory() {
  constexpr int kMmapThreshold = 32 << 20;  // bytes; glibc's maximum on 64-bit
  constexpr int kTrimThreshold = 512 << 20;  // bytes
  mallopt(M_MMAP_THRESHOLD, kMmapThreshold);
  mallopt(M_TRIM_THRESHOLD, kTrimThreshold);
}

}  // namespace coscad
