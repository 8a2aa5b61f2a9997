#pragma once

// Fork and join, told to ThreadSanitizer. Debian's oneTBB is not built with it, so the
// synchronization inside TBB's scheduler (a task's start after its spawn, the caller's
// return after every task has ended) is invisible to it, and every result a worker
// writes and the caller then reads looks like a race. A ForkJoin around each parallel
// region states those two edges; without ThreadSanitizer it compiles to nothing.
//
//   ForkJoin fj;                        // before the region: the caller's writes so far
//   tbb::parallel_for(..., [&](...) {
//       ForkJoin::Task task;            // first thing in every task
//       ...
//   });                                 // the Task's end releases what the task wrote
//   fj.joined();                        // after the region: the caller sees all of it
//
// The edges go through two process-wide addresses, not through the ForkJoin: a task
// cannot reach its ForkJoin without reading its closure, which is itself written by the
// spawning thread. The price: tasks of unrelated regions look ordered too, so a race
// between sibling tasks of nested regions (the BVH build's) may go unseen.

#if defined(__SANITIZE_THREAD__)
#define SNELL_TSAN_ANNOTATE 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define SNELL_TSAN_ANNOTATE 1
#endif
#endif

#ifdef SNELL_TSAN_ANNOTATE
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

namespace snell {

class ForkJoin {
  public:
    ForkJoin() { release(&fork_point); }
    ForkJoin(const ForkJoin&) = delete;
    ForkJoin& operator=(const ForkJoin&) = delete;
    // After the parallel region has returned.
    void joined() { acquire(&join_point); }

    class Task {
      public:
        Task() { acquire(&fork_point); }
        ~Task() { release(&join_point); }
        Task(const Task&) = delete;
        Task& operator=(const Task&) = delete;
    };

  private:
#ifdef SNELL_TSAN_ANNOTATE
    static void acquire(void* p) { __tsan_acquire(p); }
    static void release(void* p) { __tsan_release(p); }
#else
    static void acquire(void*) {}
    static void release(void*) {}
#endif
    static inline char fork_point = 0, join_point = 0;
};

}  // namespace snell
