#pragma once
/// \file interrupt.hpp
/// Ctrl-C (SIGINT), SIGTERM and SIGHUP end a run cleanly: the step loop stops at the next step
/// and the caller writes out what it has, instead of the process dying with half-written files.
/// Signals after the first change nothing: the run is already stopping, and its summary is
/// written all the same. Schedulers and timeout(1) signal a whole process group, and impatient
/// users press Ctrl-C twice; neither may cost the summary. (SIGKILL, which no process can catch,
/// still ends a run at once.) SIGXFSZ is ignored, so that exceeding a file-size limit
/// (ulimit -f) makes the write fail with EFBIG, which the writers report, instead of killing
/// the process mid-row.

#include <csignal>

#include <unistd.h>

namespace springs {

namespace detail {
inline volatile std::sig_atomic_t& interrupt_flag() {
  static volatile std::sig_atomic_t flag = 0;
  return flag;
}
extern "C" inline void springs_on_interrupt(int signal_number) {
  // Re-installed for the systems where signal() resets the handler after one delivery.
  std::signal(signal_number, springs_on_interrupt);
  if (interrupt_flag() == 0) {
    interrupt_flag() = signal_number;
    return;
  }
  // write(2) is async-signal-safe; the result is ignored, there is nothing to do if it fails.
  static const char note[] = "springs: already stopping; the summary is being written\n";
  [[maybe_unused]] const auto written = ::write(STDERR_FILENO, note, sizeof note - 1);
}
}  // namespace detail

/// Installs the handler for SIGINT, SIGTERM and SIGHUP and ignores SIGXFSZ (call once, from main).
inline void install_interrupt_handler() {
  std::signal(SIGINT, detail::springs_on_interrupt);
  std::signal(SIGTERM, detail::springs_on_interrupt);
  std::signal(SIGHUP, detail::springs_on_interrupt);
  std::signal(SIGXFSZ, SIG_IGN);
}

/// True once SIGINT, SIGTERM or SIGHUP has arrived.
inline bool interrupt_requested() { return detail::interrupt_flag() != 0; }

/// The signal that asked the run to stop (SIGINT, SIGTERM or SIGHUP), or 0 if none did.
inline int interrupt_signal() { return static_cast<int>(detail::interrupt_flag()); }

/// Thrown by an experiment of several runs when a signal stopped one of them, to skip the work
/// after it; the results finished before it are the caller's to keep.
struct Interrupted {};

/// Throws Interrupted once a stop was requested: for a long set-up (building a large system),
/// called every few thousand items so that a signal ends it within a fraction of a second.
inline void throw_if_interrupted() {
  if (interrupt_requested()) throw Interrupted{};
}

}  // namespace springs
