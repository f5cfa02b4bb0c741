#include "task_pool.h"

#include <algorithm>
#include <exception>

namespace gltf_transcoder {

struct TaskPool::Range {
  size_t count = 0, next = 0, done = 0;  // next and done under the pool's mutex
  uint64_t opened = 0;                   // the order ranges were opened in
  const std::function<void(size_t)>* fn = nullptr;
  std::exception_ptr failure;
};

TaskPool::TaskPool(unsigned threads) {
  for (unsigned t = 1; t < threads; ++t) workers_.emplace_back([this] { work(); });
}

TaskPool::~TaskPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  work_ready_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void TaskPool::run_one(Range& range, std::unique_lock<std::mutex>& lock) {
  const size_t i = range.next++;
  if (range.next == range.count) ranges_.erase(std::find(ranges_.begin(), ranges_.end(), &range));
  lock.unlock();
  std::exception_ptr failure;
  try {
    (*range.fn)(i);
  } catch (...) {
    failure = std::current_exception();
  }
  lock.lock();
  if (failure && !range.failure) range.failure = failure;
  if (++range.done == range.count) range_done_.notify_all();
}

void TaskPool::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    work_ready_.wait(lock, [this] { return stopping_ || !ranges_.empty(); });
    if (ranges_.empty()) return;  // stopping, and nothing left
    run_one(*ranges_.front(), lock);
  }
}

void TaskPool::run(size_t n, const std::function<void(size_t)>& fn) {
  if (n == 0) return;
  if (workers_.empty()) {
    for (size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  Range range;
  range.count = n;
  range.fn = &fn;
  std::unique_lock<std::mutex> lock(mutex_);
  range.opened = opened_++;
  ranges_.push_back(&range);
  work_ready_.notify_all();
  range_done_.notify_all();  // a thread waiting for its own range may help with this one
  while (range.next < range.count) run_one(range, lock);
  // While other threads finish its last indices, this thread takes indices of ranges opened
  // since (mostly the nested parts of those very indices: one large primitive's attributes and
  // their trials) instead of waiting idle; never of older ranges (the next file of a batch),
  // which would hold up this range's return.
  while (range.done < range.count) {
    if (!ranges_.empty() && ranges_.back()->opened > range.opened) run_one(*ranges_.back(), lock);
    else range_done_.wait(lock);
  }
  if (range.failure) std::rethrow_exception(range.failure);
}

}  // namespace gltf_transcoder
