#include "intent/common/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace intent {
namespace {

bool g_quiet = false;

std::string format_duration(double seconds) {
  if (!(seconds >= 0) || seconds > 1e7) return "--:--";
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

}  // namespace

void Progress::set_quiet(bool quiet) { g_quiet = quiet; }

Progress::Progress(std::string label, std::int64_t total, std::string unit, double log_every_s, std::int64_t first)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(std::max<std::int64_t>(total, 1)),
      log_every_s_(log_every_s),
      terminal_(::isatty(STDERR_FILENO) == 1),
      first_(first),
      last_done_(first),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  if (!finished_) finish();
}

void Progress::update(std::int64_t done, const std::string& status) {
  last_done_ = done;
  if (g_quiet) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  if (since < (terminal_ ? 0.1 : log_every_s_)) return;
  last_draw_ = now;
  draw(done, status, false);
}

void Progress::finish(const std::string& status) {
  if (finished_) return;
  finished_ = true;
  if (!g_quiet) draw(last_done_, status, true);
}

void Progress::draw(std::int64_t done, const std::string& status, bool final) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done - first_) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : -1.0;
  const double fraction = std::clamp(static_cast<double>(done) / static_cast<double>(total_), 0.0, 1.0);
  char rate_text[64];
  std::snprintf(rate_text, sizeof rate_text, "%.1f %s/s", rate, unit_.c_str());
  const std::string timing = final ? "in " + format_duration(elapsed) : "ETA " + format_duration(eta);
  if (terminal_) {
    constexpr int kWidth = 28;
    const int filled = static_cast<int>(fraction * kWidth);
    std::string bar(filled, '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r\033[K%s [%s] %lld/%lld  %s  %s  %s%s", label_.c_str(), bar.c_str(),
                 static_cast<long long>(done), static_cast<long long>(total_), rate_text, timing.c_str(),
                 status.c_str(), final ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s: %lld/%lld (%.0f%%)  %s  %s  %s\n", label_.c_str(), static_cast<long long>(done),
                 static_cast<long long>(total_), 100.0 * fraction, rate_text, timing.c_str(), status.c_str());
  }
  std::fflush(stderr);
}

}  // namespace intent
