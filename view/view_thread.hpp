#pragma once
// A view server on a thread of its own, for a process whose main thread has other work: forcelink-master's
// operator's screen (--view), and the bench. Serving starts in the constructor; the destructor stops the
// server, lets the views close, and joins.
#include <memory>
#include <thread>

#include <boost/asio.hpp>

#include "view/view_server.hpp"

namespace forcelink::view {

class ViewThread {
 public:
  ViewThread(ViewOptions options, StateSource& source)
      : guard_(boost::asio::make_work_guard(io_)), server_(io_, std::move(options), source) {
    server_.start();
    thread_ = std::thread([this] { io_.run(); });
  }
  ~ViewThread() {
    // The views' close handshakes get a moment; a view that does not answer is not waited for.
    boost::asio::post(io_, [this] {
      server_.stop();
      guard_.reset();
      grace_.expires_after(std::chrono::milliseconds(200));
      grace_.async_wait([this](const boost::system::error_code&) { io_.stop(); });
    });
    thread_.join();
  }
  ViewThread(const ViewThread&) = delete;
  ViewThread& operator=(const ViewThread&) = delete;
  [[nodiscard]] std::uint16_t port() const { return server_.port(); }

 private:
  boost::asio::io_context io_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> guard_;
  ViewServer server_;
  boost::asio::steady_timer grace_{io_};
  std::thread thread_;
};

}  // namespace forcelink::view
