#pragma once
/// @file parallel_for.h
/// Runs independent work items on the machine's cores: for loops whose items share nothing but read-only state
/// (e.g. evaluating a sphere correspondence at many points). An exception thrown by any item is rethrown in the
/// caller after every thread has stopped.

#include <algorithm>
#include <cstddef>
#include <exception>
#include <functional>
#include <system_error>
#include <thread>
#include <vector>

namespace genusmap {

/// Calls item(i) for every i in [0, n), on up to as many threads as the machine has cores, in contiguous chunks of at
/// least `least` items each (below that, starting a thread costs more than it gains): a loop of fewer than 2 `least`
/// items runs on the caller's thread, and so does the rest of one whose threads the system refuses to start.
inline void parallel_for(size_t n, const std::function<void(size_t)>& item, size_t least = 1024) {
  const size_t cores = std::max<size_t>(1, std::thread::hardware_concurrency());
  const size_t threads = std::min(cores, n / std::max<size_t>(1, least));
  if (threads <= 1) {
    for (size_t i = 0; i < n; ++i) item(i);
    return;
  }
  std::vector<std::exception_ptr> failures(threads);
  std::vector<std::thread> pool;
  const size_t chunk = (n + threads - 1) / threads;
  auto run = [&](size_t t) {
    try {
      for (size_t i = t * chunk; i < std::min(n, (t + 1) * chunk); ++i) item(i);
    } catch (...) {
      failures[t] = std::current_exception();
    }
  };
  size_t started = 0;
  try {
    for (; started < threads; ++started) pool.emplace_back(run, started);
  } catch (const std::system_error&) {  // no more threads: the chunks not started run here
    for (size_t t = started; t < threads; ++t) run(t);
  }
  for (std::thread& thread : pool) thread.join();
  for (const std::exception_ptr& failure : failures)
    if (failure) std::rethrow_exception(failure);
}

}  // namespace genusmap
