#include "bench_progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace multiarm::cli {
namespace {

constexpr int kBarWidth = 30;         ///< characters of the bar
constexpr std::size_t kCaption = 40;  ///< characters of the step's caption on the bar's line

std::string clock(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  std::ostringstream out;
  out << s / 3600 << ":" << std::setw(2) << std::setfill('0') << (s / 60) % 60 << ":" << std::setw(2) << s % 60;
  return out.str();
}

}  // namespace

BenchProgress::BenchProgress(std::size_t total, std::ostream& out, bool terminal)
    : total_(total), out_(out), terminal_(terminal) {}

bool BenchProgress::stderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

void BenchProgress::begin(const std::string& what) {
  what_ = what;
  if (terminal_) {
    draw();
  } else {
    out_ << "bench: [" << done_ << "/" << total_ << " cells] " << what << "\n" << std::flush;
  }
}

void BenchProgress::tick() {
  ++done_;
  if (terminal_) draw();
}

void BenchProgress::finish() {
  if (terminal_) {
    draw();
    out_ << "\n" << std::flush;
  } else {
    out_ << "bench: [" << done_ << "/" << total_ << " cells] done\n" << std::flush;
  }
}

void BenchProgress::draw() {
  const double fraction = total_ ? static_cast<double>(done_) / static_cast<double>(total_) : 1.0;
  const int filled = static_cast<int>(fraction * kBarWidth);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  // The ETA assumes the remaining cells take as long as the finished ones on average.
  const std::string eta = done_ ? clock(elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_))
                                : std::string("--:--:--");
  std::string caption = what_.size() > kCaption ? what_.substr(0, kCaption - 1) + "~" : what_;
  out_ << "\r\033[K[" << std::string(static_cast<std::size_t>(filled), '#')
       << std::string(static_cast<std::size_t>(kBarWidth - filled), '.') << "] " << done_ << "/" << total_ << " ETA "
       << eta << "  " << caption << std::flush;
}

}  // namespace multiarm::cli
