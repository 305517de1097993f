#pragma once
// oneTBB's <tbb/blocked_range.h> in the ThreadSanitizer build: see rope_tsan_threads.h.
#include "rope_tsan_threads.h"
