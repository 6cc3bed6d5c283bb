#include "reconplan/util/progress.h"

#include <unistd.h>

#include <cstdio>

#include <spdlog/spdlog.h>

namespace reconplan {

namespace {

// The bar is redrawn at most this often, so that tight loops calling update() stay cheap.
constexpr double kRedrawInterval_s = 0.1;
constexpr int kBarWidth = 30;

double seconds_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

std::string format_duration(double s) {
  char buffer[32];
  if (s < 60.0) std::snprintf(buffer, sizeof buffer, "%.1fs", s);
  else if (s < 3600.0) std::snprintf(buffer, sizeof buffer, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else std::snprintf(buffer, sizeof buffer, "%dh%02dm", static_cast<int>(s) / 3600, (static_cast<int>(s) / 60) % 60);
  return buffer;
}

}  // namespace

Progress::Progress(std::string label, std::uint64_t total, double line_interval_s)
    : label_(std::move(label)),
      total_(total),
      line_interval_s_(line_interval_s),
      tty_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  // Unwinding past an unfinished bar: end its line so that the error message starts on its own.
  std::lock_guard lock(mutex_);
  if (tty_ && !finished_ && last_draw_ != start_) std::fputs("\n", stderr);
}

void Progress::update(std::uint64_t done, const std::string& status) {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  done_ = done;
  if (!status.empty()) status_ = status;
  const auto now = std::chrono::steady_clock::now();
  const double since = seconds_between(last_draw_, now);
  if (since >= (tty_ ? kRedrawInterval_s : line_interval_s_)) {
    last_draw_ = now;
    draw(false);
  }
}

void Progress::finish(const std::string& status, bool complete) {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  if (total_ > 0 && complete) done_ = std::max(done_, total_);
  if (!status.empty()) status_ = status;
  finished_ = true;
  last_draw_ = std::chrono::steady_clock::now();
  draw(true);
}

void Progress::finish_if_shown(const std::string& status) {
  {
    std::lock_guard lock(mutex_);
    if (finished_) return;
    if (last_draw_ == start_) {  // never drawn
      finished_ = true;
      return;
    }
  }
  finish(status);
}

void Progress::draw(bool final_line) {
  const double elapsed = seconds_between(start_, std::chrono::steady_clock::now());
  std::string counter = std::to_string(done_);
  if (total_ > 0) {
    counter += '/';
    counter += std::to_string(total_);
  }
  const double fraction = total_ > 0 ? std::min(1.0, static_cast<double>(done_) / static_cast<double>(total_)) : 0.0;
  std::string timing = format_duration(elapsed);
  if (!final_line && total_ > 0 && done_ > 0 && fraction < 1.0) {
    timing += ", ETA " + format_duration(elapsed * (1.0 - fraction) / fraction);
  }
  const std::string status = status_.empty() ? "" : " " + status_;

  if (tty_) {
    std::string bar;
    if (total_ > 0) {
      const int filled = static_cast<int>(fraction * kBarWidth);
      bar.reserve(kBarWidth + 8);
      bar += '[';
      bar.append(static_cast<std::size_t>(filled), '#');
      bar.append(static_cast<std::size_t>(kBarWidth - filled), '.');
      bar += "] ";
      bar += std::to_string(static_cast<int>(fraction * 100.0));
      bar += "% ";
    }
    // \r and erase-to-end-of-line: redraw in place; the final state stays on its own line.
    std::fprintf(stderr, "\r%s %s%s (%s)%s\033[K%s", label_.c_str(), bar.c_str(), counter.c_str(), timing.c_str(),
                 status.c_str(), final_line ? "\n" : "");
    std::fflush(stderr);
  } else if (final_line) {
    spdlog::info("{}: done, {} in {}{}", label_, counter, timing, status);
  } else {
    const std::string percent = total_ > 0 ? " (" + std::to_string(static_cast<int>(fraction * 100.0)) + "%)" : "";
    spdlog::info("{}: {}{}, {}{}", label_, counter, percent, timing, status);
  }
}

}  // namespace reconplan
