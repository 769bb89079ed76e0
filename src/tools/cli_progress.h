// SPDX-License-Identifier: Apache-2.0
// A CLI's progress on stderr ("<tool>: <stage> <percent> %"): the current stage and, where it is
// known, its percent, rewritten in place on one line — only when stderr is a terminal (a log or a
// pipe gets nothing but the final summary line).  Header-only; used by polyvol-render and
// polyvol-bake.
#ifndef POLYVOL_SRC_TOOLS_CLI_PROGRESS_H
#define POLYVOL_SRC_TOOLS_CLI_PROGRESS_H

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

namespace media::cli {

class CliProgress {
 public:
  // enabled: and only when stderr is a terminal.
  explicit CliProgress(std::string tool, bool enabled = true)
      : tool_(std::move(tool)), enabled_(enabled && ::isatty(STDERR_FILENO) == 1) {}
  ~CliProgress() { clear(); }
  CliProgress(const CliProgress&) = delete;
  CliProgress& operator=(const CliProgress&) = delete;

  // A new stage ("baking the medium table 512x128"), shown at once.
  void stage(const std::string& name) {
    stage_ = name;
    percent_ = -1;
    draw();
  }
  // The fraction done of the current stage (clamped to [0, 1]; NaN ignored): redrawn when the
  // whole percent changes, at most every 100 ms (and at 100 %).
  void fraction(double f) {
    if (!enabled_ || !(f >= 0.0)) return;
    const int p = int(std::floor(100.0 * std::min(f, 1.0)));
    const auto now = std::chrono::steady_clock::now();
    if (p == percent_ || (p < 100 && now - last_ < std::chrono::milliseconds(100))) return;
    percent_ = p;
    last_ = now;
    draw();
  }
  bool enabled() const { return enabled_; }
  // Removes the progress line (before a message or the summary).
  void clear() {
    if (!enabled_ || !shown_) return;
    std::fputs("\r\x1b[K", stderr);
    std::fflush(stderr);
    shown_ = false;
  }

 private:
  void draw() {
    if (!enabled_) return;
    if (percent_ >= 0) std::fprintf(stderr, "\r%s: %s %d %%\x1b[K", tool_.c_str(), stage_.c_str(), percent_);
    else std::fprintf(stderr, "\r%s: %s\x1b[K", tool_.c_str(), stage_.c_str());
    std::fflush(stderr);
    shown_ = true;
  }

  std::string tool_;
  bool enabled_, shown_ = false;
  std::string stage_;
  int percent_ = -1;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace media::cli

#endif  // POLYVOL_SRC_TOOLS_CLI_PROGRESS_H
