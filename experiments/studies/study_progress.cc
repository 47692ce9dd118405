#include "experiments/studies/study_progress.h"

#include <unistd.h>

#include <cmath>

namespace twoview {

StudyProgress::StudyProgress(int total, int skipped, FILE* stream)
    : total_(total),
      skipped_(skipped),
      stream_(stream),
      tty_(isatty(fileno(stream)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {
  std::fprintf(stream_, "study: %d jobs to run, %d already done\n", total_, skipped_);
  std::fflush(stream_);
}

std::string StudyProgress::FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof(buf), "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  else if (s >= 60)
    std::snprintf(buf, sizeof(buf), "%ldm%02lds", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof(buf), "%lds", s);
  return buf;
}

void StudyProgress::JobDone(bool ok) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  if (!ok) ++failed_;
  Draw(false);
}

void StudyProgress::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  Draw(true);
}

void StudyProgress::Draw(bool final_line) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = done_ > 0 ? elapsed / done_ * (total_ - done_) : NAN;
  const int percent = total_ > 0 ? 100 * done_ / total_ : 100;
  if (tty_) {
    const int width = 30;
    const int filled = total_ > 0 ? width * done_ / total_ : width;
    std::string bar(filled, '=');
    if (filled < width) bar += '>' + std::string(width - filled - 1, ' ');
    std::fprintf(stream_, "\r[%s] %d/%d %3d%%  not ok %d  elapsed %s  ETA %s   ", bar.c_str(),
                 done_, total_, percent, failed_, FormatDuration(elapsed).c_str(),
                 FormatDuration(eta).c_str());
    if (final_line) std::fprintf(stream_, "\n");
    std::fflush(stream_);
    return;
  }
  // Plain lines: every 5 % or 30 s, and at the end.
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (!final_line && percent / 5 == last_percent_printed_ / 5 && since < 30) return;
  if (final_line && done_ == last_done_printed_) return;
  last_percent_printed_ = percent;
  last_done_printed_ = done_;
  last_print_ = now;
  std::fprintf(stream_, "study: %d/%d (%d%%) done, %d not ok, elapsed %s, ETA %s\n", done_, total_,
               percent, failed_, FormatDuration(elapsed).c_str(), FormatDuration(eta).c_str());
  std::fflush(stream_);
}

}  // namespace twoview
