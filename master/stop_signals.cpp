#include "master/stop_signals.hpp"

#include <csignal>

namespace forcelink::master {

StopSignals::StopSignals() : signals_(io_, SIGINT, SIGTERM, SIGHUP) {
  for (int sig : {SIGQUIT, SIGTSTP}) signals_.add(sig);
  std::signal(SIGPIPE, SIG_IGN);  // a disposition, not a handler: nothing for the signal_set to serve
  // One signal is enough: the trial ends, and a second one meanwhile changes nothing.
  signals_.async_wait([this](const boost::system::error_code& ec, int) {
    if (!ec) stop_.store(true);
  });
  thread_ = std::thread([this] { io_.run(); });
}

StopSignals::~StopSignals() {
  boost::system::error_code ignored;
  signals_.cancel(ignored);  // run() returns once the wait is cancelled
  thread_.join();
}

}  // namespace forcelink::master
