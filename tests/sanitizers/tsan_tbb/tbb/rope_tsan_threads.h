#pragma once
// The part of oneTBB's API that rope uses, on plain std::threads, for the ThreadSanitizer build
// only (ROPE_SANITIZE=thread, cmake/RopeSanitizers.cmake puts this folder before the system's
// include path, so every `#include <tbb/...>` of rope lands here).
//
// Why: Debian's libtbb is not instrumented, so TSan does not see the synchronisation of its
// scheduler (its task pools and waits are its own atomics and futexes), and reports every task
// that a worker runs as a race with the thread that spawned it. Here every parallel construct is
// std::thread creation and join, which TSan understands, and nothing else synchronises the
// threads: two pieces of work that run concurrently in rope's code share no happens-before edge
// through this file, so a race between them is reported.
//
// The semantics rope relies on are kept: parallel_for splits its blocked_range as TBB does (in
// halves down to the grain size) and calls the body once per piece, concurrently; task_arena(n)
// runs what it executes on n threads, inherited by the threads it starts; a task_group's tasks
// run concurrently with their caller until wait(); enumerable_thread_specific gives each thread
// its own element; exceptions are rethrown in the caller after every thread has finished. Where
// TBB would use the machine's cores, this uses at least two threads, so that a one-core machine
// still runs the loops concurrently. parallel_sort is std::sort (its comparisons share nothing).

#if defined(__has_feature)
#if !__has_feature(thread_sanitizer)
#error "tests/sanitizers/tsan_tbb replaces oneTBB in the ThreadSanitizer build only"
#endif
#elif !defined(__SANITIZE_THREAD__)
#error "tests/sanitizers/tsan_tbb replaces oneTBB in the ThreadSanitizer build only"
#endif

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <iterator>
#include <mutex>
#include <system_error>
#include <thread>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace tbb {

namespace rope_tsan {

// The concurrency of the task_arena the calling thread executes in (0: none).
inline thread_local int arena_concurrency = 0;

inline int defaultConcurrency() {
  return std::max(2, static_cast<int>(std::thread::hardware_concurrency()));
}

inline int currentConcurrency() {
  return arena_concurrency > 0 ? arena_concurrency : defaultConcurrency();
}

// Runs share(t) for t in [0, n): share 0 on the calling thread, the others on new threads that
// execute in the caller's arena. Returns once all have finished; then rethrows the first
// exception, if any. A thread that cannot be started leaves its share to the caller.
template <class Share>
void runShares(int n, const Share& share) {
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(n));
  const int arena = arena_concurrency;
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(n));
  int started = 1;
  for (; started < n; ++started) {
    try {
      threads.emplace_back([&share, &errors, arena, t = started] {
        arena_concurrency = arena;
        try {
          share(t);
        } catch (...) {
          errors[static_cast<std::size_t>(t)] = std::current_exception();
        }
      });
    } catch (const std::system_error&) {
      break;
    }
  }
  for (int t = 0; t < n; ++t) {
    if (t != 0 && t < started) continue;
    try {
      share(t);
    } catch (...) {
      errors[static_cast<std::size_t>(t)] = std::current_exception();
    }
  }
  for (std::thread& thread : threads) thread.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace rope_tsan

struct split {};

template <class Value>
class blocked_range {
 public:
  using const_iterator = Value;
  using size_type = std::size_t;

  blocked_range(Value begin, Value end, size_type grainsize = 1)
      : begin_(begin), end_(end), grainsize_(grainsize) {}
  // The upper half of r; r keeps the lower (TBB's splitting constructor).
  blocked_range(blocked_range& r, split)
      : begin_(r.begin_ + (r.end_ - r.begin_) / 2), end_(r.end_), grainsize_(r.grainsize_) {
    r.end_ = begin_;
  }

  const_iterator begin() const { return begin_; }
  const_iterator end() const { return end_; }
  size_type size() const { return static_cast<size_type>(end_ - begin_); }
  size_type grainsize() const { return grainsize_; }
  bool empty() const { return !(begin_ < end_); }
  bool is_divisible() const { return grainsize_ < size(); }

 private:
  Value begin_;
  Value end_;
  size_type grainsize_;
};

namespace rope_tsan {

// range split in halves down to its grain, the pieces in order.
template <class Range>
void splitInto(Range& range, std::vector<Range>& pieces) {
  if (!range.is_divisible()) {
    pieces.push_back(range);
    return;
  }
  Range upper(range, split{});
  splitInto(range, pieces);
  splitInto(upper, pieces);
}

}  // namespace rope_tsan

// body(piece) for every piece of range split down to its grain, the pieces dealt round the
// arena's threads in turn (no thread takes work from another: no synchronisation between them).
template <class Range, class Body>
void parallel_for(const Range& range, const Body& body) {
  std::vector<Range> pieces;
  if (!range.empty()) {
    Range all = range;
    rope_tsan::splitInto(all, pieces);
  }
  const int n = static_cast<int>(std::min<std::size_t>(
      static_cast<std::size_t>(rope_tsan::currentConcurrency()), pieces.size()));
  if (n <= 1) {
    for (const Range& piece : pieces) body(piece);
    return;
  }
  rope_tsan::runShares(n, [&](int t) {
    for (std::size_t i = static_cast<std::size_t>(t); i < pieces.size();
         i += static_cast<std::size_t>(n)) {
      body(pieces[i]);
    }
  });
}

template <class Iterator>
void parallel_sort(Iterator begin, Iterator end) {
  std::sort(begin, end);
}

template <class Iterator, class Compare>
void parallel_sort(Iterator begin, Iterator end, const Compare& compare) {
  std::sort(begin, end, compare);
}

class task_arena {
 public:
  static constexpr int automatic = -1;

  explicit task_arena(int max_concurrency = automatic, unsigned reserved_for_masters = 1)
      : max_concurrency_(max_concurrency) {
    (void)reserved_for_masters;
  }

  void initialize() {}
  void initialize(int max_concurrency, unsigned reserved_for_masters = 1) {
    (void)reserved_for_masters;
    max_concurrency_ = max_concurrency;
  }

  int max_concurrency() const {
    return max_concurrency_ > 0 ? max_concurrency_ : rope_tsan::defaultConcurrency();
  }

  template <class F>
  decltype(auto) execute(F&& f) {
    struct Restore {
      int saved;
      ~Restore() { rope_tsan::arena_concurrency = saved; }
    } restore{rope_tsan::arena_concurrency};
    rope_tsan::arena_concurrency = max_concurrency();
    return std::forward<F>(f)();
  }

 private:
  int max_concurrency_;
};

namespace this_task_arena {
inline int max_concurrency() { return rope_tsan::currentConcurrency(); }
}  // namespace this_task_arena

namespace info {
inline int default_concurrency(int numa_node = -1) {
  (void)numa_node;
  return rope_tsan::defaultConcurrency();
}
}  // namespace info

enum task_group_status { not_complete, complete, canceled };

// Each task on a thread of its own, started by run() and joined by wait() (or the destructor).
// run() and wait() are called by the thread that owns the group, as rope does.
class task_group {
 public:
  task_group() = default;
  task_group(const task_group&) = delete;
  task_group& operator=(const task_group&) = delete;
  ~task_group() { join(); }

  template <class F>
  void run(F&& f) {
    std::exception_ptr& error = errors_.emplace_back();
    threads_.emplace_back(
        [&error, arena = rope_tsan::arena_concurrency, task = std::decay_t<F>(std::forward<F>(f))] {
          rope_tsan::arena_concurrency = arena;
          try {
            task();
          } catch (...) {
            error = std::current_exception();
          }
        });
  }

  task_group_status wait() {
    join();
    std::exception_ptr first;
    for (const std::exception_ptr& e : errors_) {
      if (e && !first) first = e;
    }
    errors_.clear();
    if (first) std::rethrow_exception(first);
    return complete;
  }

  template <class F>
  task_group_status run_and_wait(F&& f) {
    run(std::forward<F>(f));
    return wait();
  }

 private:
  void join() {
    for (std::thread& thread : threads_) thread.join();
    threads_.clear();
  }

  std::deque<std::thread> threads_;
  std::deque<std::exception_ptr> errors_;  // one per task, stable while the task runs
};

namespace rope_tsan {

// Each thread's elements of the live enumerable_thread_specific instances, by instance id (ids
// are never reused, so a stale entry is never found again). Looked up without a lock: only the
// first local() of a thread in an instance locks the instance.
inline std::unordered_map<std::uint64_t, void*>& threadElements() {
  thread_local std::unordered_map<std::uint64_t, void*> elements;
  return elements;
}

inline std::uint64_t nextInstanceId() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace rope_tsan

template <class T>
class enumerable_thread_specific {
  using Elements = std::deque<T>;  // references stay valid as it grows

 public:
  using value_type = T;
  using reference = T&;
  using const_reference = const T&;
  using iterator = typename Elements::iterator;
  using const_iterator = typename Elements::const_iterator;
  using size_type = typename Elements::size_type;

  enumerable_thread_specific() = default;
  enumerable_thread_specific(const enumerable_thread_specific&) = delete;
  enumerable_thread_specific& operator=(const enumerable_thread_specific&) = delete;
  ~enumerable_thread_specific() { rope_tsan::threadElements().erase(id_); }

  T& local() {
    bool exists = false;
    return local(exists);
  }

  T& local(bool& exists) {
    auto& mine = rope_tsan::threadElements();
    const auto found = mine.find(id_);
    exists = found != mine.end();
    if (exists) return *static_cast<T*>(found->second);
    std::lock_guard<std::mutex> lock(mutex_);
    T& element = elements_.emplace_back();
    mine.emplace(id_, &element);
    return element;
  }

  size_type size() const { return elements_.size(); }
  bool empty() const { return elements_.empty(); }
  iterator begin() { return elements_.begin(); }
  iterator end() { return elements_.end(); }
  const_iterator begin() const { return elements_.begin(); }
  const_iterator end() const { return elements_.end(); }

  // Forgets every element; the next local() of any thread makes a new one.
  void clear() {
    rope_tsan::threadElements().erase(id_);
    elements_.clear();
    id_ = rope_tsan::nextInstanceId();
  }

  template <class F>
  void combine_each(F f) {
    for (T& element : elements_) f(element);
  }

 private:
  std::uint64_t id_ = rope_tsan::nextInstanceId();
  std::mutex mutex_;
  Elements elements_;
};

}  // namespace tbb
