#include "util/worker_pool.h"

namespace synergy {

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void WorkerPool::grow(int workers) {
  while (static_cast<int>(threads_.size()) < workers) {
    const int index = static_cast<int>(threads_.size());
    threads_.emplace_back([this, index] { work(index); });
  }
}

void WorkerPool::work(int index) {
  std::uint64_t seen = 0;
  for (;;) {
    const std::function<void(int)>* job = nullptr;
    int block = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      block = index + 1;  // worker w runs block w + 1 (block 0 is the caller's)
      if (block >= blocks_) continue;
      job = job_;
    }
    std::exception_ptr err;
    try {
      (*job)(block);
    } catch (...) {
      err = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (err && !error_) error_ = err;
      if (--pending_ == 0) done_.notify_one();
    }
  }
}

void WorkerPool::run(int blocks, const std::function<void(int)>& f) {
  if (blocks <= 0) return;
  if (blocks == 1) {
    f(0);
    return;
  }
  grow(blocks - 1);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &f;
    blocks_ = blocks;
    pending_ = blocks - 1;
    error_ = nullptr;
    ++generation_;
  }
  wake_.notify_all();
  std::exception_ptr mine;
  try {
    f(0);
  } catch (...) {
    mine = std::current_exception();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return pending_ == 0; });
  job_ = nullptr;
  if (mine) std::rethrow_exception(mine);
  if (error_) std::rethrow_exception(error_);
}

}  // namespace synergy
