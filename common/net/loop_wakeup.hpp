#pragma once
// How a real-time loop wakes its network thread: write(2) to an eventfd that the network thread waits on with
// Asio. The loop side takes no lock, allocates nothing and posts no handler; several notifications between
// two waits coalesce into one wake-up (the mailboxes hold only the latest value anyway).
#include <functional>

#include <boost/asio.hpp>

namespace forcelink {

class LoopWakeup {
 public:
  explicit LoopWakeup(boost::asio::io_context& io);

  /// Loop thread.
  void notify() noexcept;
  /// Network thread: calls on_wake after each (coalesced) notify, until close().
  void wait(std::function<void()> on_wake);
  void close();

 private:
  int fd_;
  boost::asio::posix::stream_descriptor descriptor_;
};

}  // namespace forcelink
