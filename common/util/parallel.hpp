#pragma once
// Exceptions out of OpenMP regions. An exception that leaves a structured block of an OpenMP region ends the
// process (std::terminate: exit 134, no message), so every region in common/ runs its work through a
// ParallelErrors: the first exception thrown on any thread is kept, the remaining work of the region is
// skipped, and the exception is thrown again on the calling thread once the region has ended (a std::bad_alloc
// under a memory limit then reaches stage::run as "out of memory" instead of aborting).
//
//   util::ParallelErrors errors;
//   #pragma omp parallel for
//   for (int i = 0; i < n; ++i) errors.run([&] { work(i); });
//   errors.rethrow();
//
// In a region with per-thread set-up before a worksharing loop, run the set-up through errors.run too: every
// thread must still reach the loop (a worksharing construct is met by the whole team), and a failed set-up
// makes each thread skip its iterations. tests/reliability checks that every `#pragma omp parallel` in
// common/ is preceded by one.
#include <atomic>
#include <exception>
#include <mutex>

namespace rfcorr::util {

class ParallelErrors {
 public:
  /// Runs `work()` unless some earlier work of the region failed; whatever it throws is kept, not propagated.
  /// @param[in] work  a callable without arguments
  template <class Work>
  void run(Work&& work) noexcept {
    if (failed_.load(std::memory_order_relaxed)) return;
    try {
      work();
    } catch (...) {
      keep(std::current_exception());
    }
  }
  /// True once some work failed (a long loop body may test it to stop early).
  bool failed() const noexcept { return failed_.load(std::memory_order_relaxed); }
  /// Throws the first kept exception, if any. Call after the region, on the thread that opened it.
  void rethrow() const {
    if (first_) std::rethrow_exception(first_);
  }

 private:
  void keep(std::exception_ptr e) noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!first_) first_ = std::move(e);
    failed_.store(true, std::memory_order_relaxed);
  }
  std::atomic<bool> failed_{false};
  std::mutex mutex_;
  std::exception_ptr first_;
};

}  // namespace rfcorr::util
