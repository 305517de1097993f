#pragma once
// oneTBB's <tbb/task_group.h> in the ThreadSanitizer build: see rope_tsan_threads.h.
#include "rope_tsan_threads.h"
