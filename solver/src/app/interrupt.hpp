// SIGINT and SIGTERM during a run: the handler only records the signal; the time loop checks it
// between steps and stops cleanly (checkpoint, summary with status "interrupted", exit 4). The
// handler is one-shot (SA_RESETHAND): a second Ctrl-C ends the process at once, and the
// checkpoint, written to a temporary file and renamed, is then the previous one.
#pragma once

namespace sluice {

class InterruptGuard {
 public:
  InterruptGuard();   // installs the handlers
  ~InterruptGuard();  // restores the previous ones
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  // The signal received since construction (SIGINT or SIGTERM), 0 if none.
  int signal() const;
  // "SIGINT", "SIGTERM".
  static const char* name(int signal);
};

}  // namespace sluice
