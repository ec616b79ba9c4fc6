#pragma once
// Progress of a benchmark campaign on stderr: a bar with an ETA, redrawn in place, when stderr is
// a terminal; one plain line per step otherwise (logs, CI, Slurm's output files).
#include <chrono>
#include <cstddef>
#include <iosfwd>
#include <string>

namespace multiarm::cli {

class BenchProgress {
 public:
  /// @p total cells; @p terminal: draw the bar (else plain lines) on @p out.
  BenchProgress(std::size_t total, std::ostream& out, bool terminal);
  /// Whether standard error is a terminal (then the bar is drawn).
  static bool stderrIsTerminal();
  /// Starts a step of the campaign (plain lines: printed; bar: its caption).
  void begin(const std::string& what);
  /// One cell done.
  void tick();
  /// Ends the bar's line (nothing in plain mode).
  void finish();

 private:
  void draw();
  std::size_t total_, done_ = 0;
  std::ostream& out_;
  bool terminal_;
  std::string what_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace multiarm::cli
