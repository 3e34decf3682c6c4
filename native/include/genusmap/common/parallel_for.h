#pragma once
/// @file parallel_for.h
/// Runs independent work on the machine's cores: loops whose items share nothing but read-only state (e.g. evaluating
/// a sphere correspondence at many points), and loops split into a fixed number of blocks whose partial results the
/// caller combines in block order (sums over a mesh's triangles that come out the same whatever the number of cores).
/// An exception thrown by any item is rethrown in the caller after every thread has stopped.

#include <algorithm>
#include <cstddef>
#include <exception>
#include <functional>
#include <new>
#include <system_error>
#include <thread>
#include <vector>

namespace genusmap {

/// Calls block(b, begin, end) for every b in [0, blocks), [begin, end) the b-th of `blocks` contiguous ranges of
/// [0, n) of ceil(n / blocks) items (the last ones shorter or empty): the blocks depend on n and `blocks` only, not
/// on the machine. They run
/// on up to as many threads as the machine has cores, and on the caller's thread alone where n is below 2 `least`
/// (starting a thread would cost more than it gains) or the system refuses to start threads.
inline void parallel_blocks(size_t n, size_t blocks, const std::function<void(size_t, size_t, size_t)>& block,
                            size_t least = 1024) {
  blocks = std::max<size_t>(1, blocks);
  const size_t size = (n + blocks - 1) / blocks;
  auto run_block = [&](size_t b) {
    const size_t begin = std::min(n, b * size), end = std::min(n, begin + size);
    block(b, begin, end);
  };
  const size_t cores = std::max<size_t>(1, std::thread::hardware_concurrency());
  const size_t threads = std::min({cores, blocks, n / std::max<size_t>(1, least)});
  if (threads <= 1) {
    for (size_t b = 0; b < blocks; ++b) run_block(b);
    return;
  }
  // Thread t runs blocks t, t + threads, ...; the caller's thread is thread 0.
  std::vector<std::exception_ptr> failures(threads);
  auto run = [&](size_t t) {
    try {
      for (size_t b = t; b < blocks; b += threads) run_block(b);
    } catch (...) {
      failures[t] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  size_t started = 1;
  try {
    pool.reserve(threads - 1);
    for (; started < threads; ++started) pool.emplace_back(run, started);
  } catch (const std::system_error&) {  // no more threads: the blocks not started run here
  } catch (const std::bad_alloc&) {
  }
  run(0);
  for (size_t t = started; t < threads; ++t) run(t);
  for (std::thread& thread : pool) thread.join();
  for (const std::exception_ptr& failure : failures)
    if (failure) std::rethrow_exception(failure);
}

/// Calls item(i) for every i in [0, n), on up to as many threads as the machine has cores, in contiguous chunks of
/// about n / threads items, no more threads than n / `least` (below that, starting a thread costs more than it
/// gains): a loop of fewer than 2 `least` items runs on the caller's thread, and so does the rest of one whose
/// threads the system refuses to start.
inline void parallel_for(size_t n, const std::function<void(size_t)>& item, size_t least = 1024) {
  const size_t cores = std::max<size_t>(1, std::thread::hardware_concurrency());
  const size_t chunks = std::max<size_t>(1, std::min(cores, n / std::max<size_t>(1, least)));
  parallel_blocks(
      n, chunks,
      [&](size_t, size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) item(i);
      },
      least);
}

}  // namespace genusmap
