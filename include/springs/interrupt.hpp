#pragma once
/// \file interrupt.hpp
/// Ctrl-C (SIGINT), SIGTERM and SIGHUP end a run cleanly: the step loop stops at the next step
/// and the caller writes out what it has, instead of the process dying with half-written files.
/// A second signal while the first is being handled ends the process at once (the default
/// action), for a run whose clean-up hangs. SIGXFSZ is ignored, so that exceeding a file-size
/// limit (ulimit -f) makes the write fail with EFBIG, which the writers report, instead of
/// killing the process mid-row.

#include <csignal>

namespace springs {

namespace detail {
inline volatile std::sig_atomic_t& interrupt_flag() {
  static volatile std::sig_atomic_t flag = 0;
  return flag;
}
extern "C" inline void springs_on_interrupt(int signal_number) {
  if (interrupt_flag() != 0) {
    std::signal(signal_number, SIG_DFL);
    std::raise(signal_number);
    return;
  }
  interrupt_flag() = signal_number;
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

}  // namespace springs
