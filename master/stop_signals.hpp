#pragma once
// The master's signals, handled as the other programs handle theirs: an Asio signal_set, on an io_context of
// its own with one thread (the master's loop and its client have their own threads and contexts, and the
// stop is a flag they poll). SIGINT, SIGTERM, SIGHUP (the terminal went away), SIGQUIT (Ctrl-\) and SIGTSTP
// (Ctrl-Z) all end the trial: the device renders zero on its way out, where the default actions would leave
// its last force on it (a core dump, or a stopped process holding a DAC's last volts). A closed pipe
// (--record /dev/stdout | head) is a write error the recorder reports, not a reason to die: SIGPIPE is
// ignored.
#include <atomic>
#include <thread>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>

namespace forcelink::master {

class StopSignals {
 public:
  /// Installs the handlers at once: construct it before anything slow (the config's load), so that a signal
  /// meanwhile ends the master cleanly instead of by the default action.
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  /// Set once a signal of the set arrived; the trial's options point at it.
  [[nodiscard]] const std::atomic<bool>& stop() const noexcept { return stop_; }
  [[nodiscard]] bool stopped() const noexcept { return stop_.load(std::memory_order_relaxed); }

 private:
  boost::asio::io_context io_;
  boost::asio::signal_set signals_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace forcelink::master
