// A fixed set of threads that runs the index ranges it is given: the files of a batch, and
// inside each file its primitives, on one pool, so that `-j N` means N threads in all, however
// the work is nested. Each index's result goes to a slot of its own, so that what the callers
// build from the results, in index order, does not depend on the number of threads.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace gltf_transcoder {

class TaskPool {
 public:
  // `threads` in all, the caller's included (threads - 1 workers; 0 counts as 1).
  explicit TaskPool(unsigned threads);
  ~TaskPool();
  TaskPool(const TaskPool&) = delete;
  TaskPool& operator=(const TaskPool&) = delete;

  // Runs fn(0) .. fn(n - 1), on the workers and the calling thread, and returns when every one
  // has returned. fn may call run() itself: the calling thread takes indices of its own range
  // until none is left, idle workers take them too (the oldest range first), and while the
  // last ones run elsewhere the calling thread takes indices of ranges opened after its own (the
  // newest first), so nothing waits on a thread that waits, and no thread idles while nested
  // work is left.
  // An exception thrown by fn is rethrown here (the first one), once the range is done.
  void run(size_t n, const std::function<void(size_t)>& fn);
  unsigned threads() const { return unsigned(workers_.size()) + 1; }

 private:
  struct Range;
  void work();
  // Takes the next index of `range` (the lock held), dropping the range from the queue once
  // every index is taken; runs it without the lock.
  void run_one(Range& range, std::unique_lock<std::mutex>& lock);

  std::mutex mutex_;
  std::condition_variable work_ready_, range_done_;
  std::deque<Range*> ranges_;  // those with indices not yet taken, oldest first
  uint64_t opened_ = 0;        // ranges opened so far
  std::vector<std::thread> workers_;
  bool stopping_ = false;
};

}  // namespace gltf_transcoder
