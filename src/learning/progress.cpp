#include "progress.h"

#include <unistd.h>

#include <cstdio>

#include "synil/core/duration_text.h"

namespace synil {
namespace detail {
namespace {

constexpr double kTerminalRefreshSeconds = 0.5;  // redraws on a terminal: at most 2 a second
constexpr double kLogRefreshSeconds = 10.0;      // lines in a log file: one per 10 s
constexpr int kBarWidth = 24;

}  // namespace

Progress::Progress(std::string label, long total, bool enabled, long first)
    : label_(std::move(label)),
      total_(total),
      first_(first),
      enabled_(enabled),
      terminal_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_ - std::chrono::hours(1)) {}

double Progress::elapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool Progress::due() const {
  return enabled_ &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count() >=
             (terminal_ ? kTerminalRefreshSeconds : kLogRefreshSeconds);
}

void Progress::update(long done, const std::string& detail, bool force) {
  if (!enabled_ || (!force && !due())) return;
  last_ = std::chrono::steady_clock::now();
  const double fraction = total_ > 0 ? static_cast<double>(done) / total_ : 1.0;
  const int filled = static_cast<int>(fraction * kBarWidth);
  const double elapsed = elapsedSeconds();
  const double eta = done > first_ ? elapsed * (total_ - done) / (done - first_) : 0.0;
  std::string bar(filled, '#');
  bar.resize(kBarWidth, '.');
  std::fprintf(stderr, "%s%s [%s] %ld/%ld %s ETA %s%s", terminal_ ? "\r\033[K" : "", label_.c_str(),
               bar.c_str(), done, total_, detail.c_str(), formatDuration(eta).c_str(),
               terminal_ ? "" : "\n");
  std::fflush(stderr);
}

void Progress::finish(const std::string& detail) {
  if (!enabled_) return;
  update(total_, detail, true);
  if (terminal_) std::fputc('\n', stderr);
}

void Progress::message(const std::string& text) {
  if (!enabled_) return;
  std::fprintf(stderr, "%s%s\n", terminal_ ? "\r\033[K" : "", text.c_str());
  last_ = std::chrono::steady_clock::now() - std::chrono::hours(1);  // redraw the bar next
}

}  // namespace detail
}  // namespace synil
