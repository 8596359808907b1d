#include "common/net/loop_wakeup.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

#include "common/error.hpp"

namespace forcelink {

LoopWakeup::LoopWakeup(boost::asio::io_context& io)
    : fd_(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)), descriptor_(io) {
  if (fd_ < 0) throw Error("eventfd failed");
  descriptor_.assign(fd_);
}

void LoopWakeup::notify() noexcept {
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(fd_, &one, sizeof one);
}

void LoopWakeup::wait(std::function<void()> on_wake) {
  descriptor_.async_wait(boost::asio::posix::stream_descriptor::wait_read,
                         [this, on_wake = std::move(on_wake)](const boost::system::error_code& ec) mutable {
                           if (ec) return;
                           std::uint64_t count = 0;
                           [[maybe_unused]] const ssize_t n = ::read(fd_, &count, sizeof count);
                           on_wake();
                           wait(std::move(on_wake));
                         });
}

void LoopWakeup::close() {
  boost::system::error_code ec;
  descriptor_.close(ec);
}

}  // namespace forcelink
