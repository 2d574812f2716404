#include "asvnav/eval/montecarlo.h"

#include <unistd.h>

#include <cstdio>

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
  std::fprintf(stderr, "%s%s: %zu/%zu runs, %.1f s elapsed, ~%.0f s left%s", lines ? "" : "\r",
               label_.c_str(), done, total_, el, rem, lines ? "\n" : "   ");
  std::fflush(stderr);
  printed_ = !lines;
}

void Progress::finish() {
  if (printed_)
    std::fputc('\n', stderr);
  printed_ = false;
}

} // namespace asvnav::eval
