#pragma once
// oneTBB's <tbb/info.h> in the ThreadSanitizer build: see rope_tsan_threads.h.
#include "rope_tsan_threads.h"
