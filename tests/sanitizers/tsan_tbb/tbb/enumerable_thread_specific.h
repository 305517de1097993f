#pragma once
// oneTBB's <tbb/enumerable_thread_specific.h> in the ThreadSanitizer build: see rope_tsan_threads.h.
#include "rope_tsan_threads.h"
