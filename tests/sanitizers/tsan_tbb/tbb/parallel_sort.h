#pragma once
// oneTBB's <tbb/parallel_sort.h> in the ThreadSanitizer build: see rope_tsan_threads.h.
#include "rope_tsan_threads.h"
