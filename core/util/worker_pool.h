// A small persistent pool of worker threads for the crowd steps: `run(blocks, f)` calls f(b) for
// every block b in [0, blocks) — block 0 on the calling thread, the others on the workers — and
// returns when all are done. The threads are created once (not per step) and sleep on a
// condition variable between runs. Which thread runs a block does not matter to the callers: each
// block writes only its own avatars, so results do not depend on the thread count.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace synergy {

class WorkerPool {
 public:
  WorkerPool() = default;
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Calls f(b) for b in [0, blocks); blocks - 1 workers are started on first need and kept.
  // Exceptions thrown by f are rethrown here (the first one). Not reentrant.
  void run(int blocks, const std::function<void(int)>& f);

  int workers() const { return static_cast<int>(threads_.size()); }

 private:
  void grow(int workers);
  void work(int index);

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int)>* job_ = nullptr;
  int blocks_ = 0;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace synergy
