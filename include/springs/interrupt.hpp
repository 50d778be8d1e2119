#pragma once
/// \file interrupt.hpp
/// Ctrl-C (SIGINT) and SIGTERM end a run cleanly: the step loop stops at the next step and the
/// caller writes out what it has, instead of the process dying with half-written files.

#include <csignal>

namespace springs {

namespace detail {
inline volatile std::sig_atomic_t& interrupt_flag() {
  static volatile std::sig_atomic_t flag = 0;
  return flag;
}
extern "C" inline void springs_on_interrupt(int) { interrupt_flag() = 1; }
}  // namespace detail

/// Installs the handler for SIGINT and SIGTERM (call once, from main).
inline void install_interrupt_handler() {
  std::signal(SIGINT, detail::springs_on_interrupt);
  std::signal(SIGTERM, detail::springs_on_interrupt);
}

/// True once SIGINT or SIGTERM has arrived.
inline bool interrupt_requested() { return detail::interrupt_flag() != 0; }

}  // namespace springs
