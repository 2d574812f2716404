#include "asvnav/eval/montecarlo.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>

namespace asvnav::eval {

bool stderr_is_terminal() {
  return ::isatty(STDERR_FILENO) == 1;
}

Progress::Progress(std::string label, std::size_t total, bool terminal, std::size_t every)
    : label_(std::move(label)), total_(total), terminal_(terminal), every_(every),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::update(std::size_t done) {
  const bool lines = every_ > 0;
  if (!lines && !terminal_)
    return;
  const auto now = std::chrono::steady_clock::now();
  if (lines ? done % every_ != 0 && done < total_
            : done < total_ && now - last_ < std::chrono::milliseconds(200))
    return;
  last_ = now;
  const double el = std::chrono::duration<double>(now - start_).count();
  const double rem =
      done ? el * static_cast<double>(total_ - done) / static_cast<double>(done) : 0.0;
  if (lines) {
    std::fprintf(stderr, "%s: %zu/%zu runs, %.1f s elapsed, ~%.0f s left\n", label_.c_str(), done,
                 total_, el, rem);
  } else {
    // [#####-----] with one mark per 1/kBar of the runs done.
    constexpr std::size_t kBar = 24;
    const std::size_t marks = total_ ? done * kBar / total_ : kBar;
    const std::string bar = std::string(marks, '#') + std::string(kBar - marks, '-');
    char eta[32] = "ETA --";
    if (done)
      std::snprintf(eta, sizeof eta, "ETA %.0f s", rem);
    std::fprintf(stderr, "\r%s: [%s] %zu/%zu runs, %.1f s elapsed, %s   ", label_.c_str(),
                 bar.c_str(), done, total_, el, eta);
  }
  std::fflush(stderr);
  printed_ = !lines;
}

std::size_t progress_every_tenth(std::size_t total) {
  return std::max<std::size_t>(1, (total + 9) / 10);
}

void Progress::finish() {
  if (printed_)
    std::fputc('\n', stderr);
  printed_ = false;
}

} // namespace asvnav::eval
