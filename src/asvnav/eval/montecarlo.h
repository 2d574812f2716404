#pragma once
// Parallel Monte Carlo runner: run i is computed on any of T std::threads, and its result is
// reduced on the calling thread strictly in run order, so every reduction (sums, pooled
// percentiles) is bit-identical for any thread count (DESIGN.md, "Randomness"). Run i draws
// its random numbers from core::RandomStream(seed, i) (see run_stream()).
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "asvnav/core/random.h"

namespace asvnav::eval {

/// The random stream of Monte Carlo run `index` of base seed `seed`.
inline core::RandomStream run_stream(std::uint64_t seed, std::size_t index) {
  return core::RandomStream(seed, static_cast<std::uint64_t>(index));
}

/// True when stderr is a terminal (progress is shown only then, DESIGN.md).
bool stderr_is_terminal();

/// Progress on stderr: with `every` > 0 one full line "label: i/N runs, T s elapsed, ~R s left"
/// after every `every`-th run and the last (for logs and pipes), else, if `terminal`, one line
/// "label: [####----] i/N runs, T s elapsed, ETA R s" refreshed at most five times a second;
/// silent otherwise. The remaining time is the elapsed time per run done times the runs left.
class Progress {
public:
  Progress(std::string label, std::size_t total, bool terminal, std::size_t every = 0);
  void update(std::size_t done);
  /// Ends the line (if anything was printed).
  void finish();

private:
  std::string label_;
  std::size_t total_;
  bool terminal_;
  std::size_t every_;
  bool printed_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

/// The `every` of Progress for a plain line after every tenth of `total` runs (at least 1).
std::size_t progress_every_tenth(std::size_t total);

struct RunnerOptions {
  std::size_t runs = 1;
  unsigned threads = 1;           ///< worker threads (0: std::thread::hardware_concurrency())
  bool progress = false;          ///< refreshed progress bar on stderr (use stderr_is_terminal())
  std::size_t progress_every = 0; ///< instead, a full stderr line every this many runs (0: off)
  std::string label = "monte carlo";
};

/// Calls `work(i)` for i = 0..runs-1 on `threads` worker threads and `reduce(i, result)` on the
/// calling thread in increasing i. At most 2 T results wait for reduction at any time, which
/// bounds memory. If work or reduce throws, the remaining runs are skipped and the exception
/// of the lowest run index is rethrown.
template <class Result, class Work, class Reduce>
void run_ordered(const RunnerOptions& opt, Work&& work, Reduce&& reduce) {
  const std::size_t n = opt.runs;
  unsigned T = opt.threads ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
  if (T > n)
    T = static_cast<unsigned>(std::max<std::size_t>(n, 1));
  const std::size_t window = 2 * static_cast<std::size_t>(T);
  Progress progress(opt.label, n, opt.progress, opt.progress_every);

  if (T <= 1) { // no threads needed; same order, same results
    for (std::size_t i = 0; i < n; ++i) {
      reduce(i, work(i));
      progress.update(i + 1);
    }
    progress.finish();
    return;
  }

  std::mutex mu;
  std::condition_variable cv;
  std::vector<std::optional<Result>> slots(window);
  std::vector<std::exception_ptr> errors(n);
  std::size_t next_claim = 0;  // next run index to hand out
  std::size_t next_reduce = 0; // next run index to reduce
  std::size_t first_error = n; // lowest failing run index
  std::vector<bool> done(window, false);

  auto worker = [&] {
    for (;;) {
      std::size_t i;
      {
        std::unique_lock lk(mu);
        cv.wait(lk, [&] {
          return next_claim >= n || first_error < n || next_claim < next_reduce + window;
        });
        if (next_claim >= n || first_error < n)
          return;
        i = next_claim++;
      }
      std::optional<Result> r;
      std::exception_ptr err;
      try {
        r.emplace(work(i));
      } catch (...) {
        err = std::current_exception();
      }
      {
        std::lock_guard lk(mu);
        if (err) {
          errors[i] = err;
          first_error = std::min(first_error, i);
        } else {
          slots[i % window] = std::move(r);
        }
        done[i % window] = true;
      }
      cv.notify_all();
    }
  };

  std::vector<std::thread> pool;
  pool.reserve(T);
  for (unsigned t = 0; t < T; ++t)
    pool.emplace_back(worker);

  std::exception_ptr reduce_error;
  while (next_reduce < n) {
    std::optional<Result> r;
    {
      std::unique_lock lk(mu);
      cv.wait(lk, [&] { return done[next_reduce % window] || first_error <= next_reduce; });
      if (first_error <= next_reduce && !done[next_reduce % window])
        break;
      if (errors[next_reduce])
        break;
      r = std::move(slots[next_reduce % window]);
      slots[next_reduce % window].reset();
      done[next_reduce % window] = false;
    }
    try {
      reduce(next_reduce, std::move(*r));
    } catch (...) {
      reduce_error = std::current_exception();
      std::lock_guard lk(mu);
      first_error = std::min(first_error, next_reduce);
      cv.notify_all();
      break;
    }
    {
      std::lock_guard lk(mu);
      ++next_reduce;
    }
    cv.notify_all();
    progress.update(next_reduce);
  }
  {
    std::lock_guard lk(mu);
    if (first_error == n && next_reduce < n)
      first_error = next_reduce;
  }
  cv.notify_all();
  for (auto& t : pool)
    t.join();
  progress.finish();
  if (reduce_error)
    std::rethrow_exception(reduce_error);
  for (std::size_t i = 0; i < n; ++i)
    if (errors[i])
      std::rethrow_exception(errors[i]);
}

} // namespace asvnav::eval
