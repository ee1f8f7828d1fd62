#include "app/progress.h"

#include <unistd.h>
#include "app/cli_args.h"

namespace bubbles {

std::string progress_line(int k, int n, double sim_time, int64_t steps, double eta_seconds) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "frame %d/%d  t=%.2f s  steps %lld  ETA %s", k, n, sim_time,
                static_cast<long long>(steps), format_duration(eta_seconds).c_str());
  return buf;
}

Progress::Style Progress::style_for(std::FILE* out, bool quiet) {
  if (quiet) return Style::Off;
  return ::isatty(::fileno(out)) ? Style::Terminal : Style::Lines;
}

Progress::Progress(std::FILE* out, Style style, int total, int already_done)
    : out_(out), style_(style), total_(total), already_done_(already_done) {}

void Progress::phase(int k, const std::string& phase) {
  if (style_ != Style::Terminal) return;
  const int done = k - 1 - already_done_;
  const double eta = done > 0 ? watch_.seconds() / done * (total_ - k + 1) : -1.0;
  std::fprintf(out_, "\r\033[Kframe %d/%d  %s ...  ETA %s", k, total_, phase.c_str(), format_duration(eta).c_str());
  open_line_ = true;
  std::fflush(out_);
}

void Progress::frame_done(int k, double sim_time, int64_t steps) {
  if (style_ == Style::Off) return;
  const int done = k - already_done_;
  const double eta = done > 0 ? watch_.seconds() / done * (total_ - k) : -1.0;
  const std::string line = progress_line(k, total_, sim_time, steps, eta);
  if (style_ == Style::Terminal) {
    std::fprintf(out_, "\r\033[K%s", line.c_str());
    open_line_ = true;
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
}

void Progress::finish() {
  if (open_line_) std::fprintf(out_, "\n");
  open_line_ = false;
  std::fflush(out_);
}

}  // namespace bubbles
