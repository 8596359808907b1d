#pragma once
// A slave of a given protocol minor (an older forcelink, say), for the tests that check what a master
// sends to each.
#include <array>
#include <cstdint>
#include <span>
#include <thread>
#include <variant>
#include <vector>

#include <boost/asio.hpp>

#include "protocol/codec.hpp"

namespace forcelink::testing {

/// A slave of protocol 1.`minor` (an older forcelink, say), one lockstep session: it welcomes in that
/// minor, records each demand's payload length and answers it in that minor's layout.
class SlaveOfMinor {
 public:
  explicit SlaveOfMinor(std::uint8_t minor)
      : minor_(minor), acceptor_(io_, {boost::asio::ip::make_address("127.0.0.1"), 0}) {
    thread_ = std::thread([this] { serve(); });
  }
  ~SlaveOfMinor() { thread_.join(); }
  [[nodiscard]] boost::asio::ip::tcp::endpoint endpoint() const { return acceptor_.local_endpoint(); }
  std::vector<std::uint32_t> demand_lengths;

 private:
  void serve() {
    boost::asio::ip::tcp::socket s = acceptor_.accept();
    protocol::FrameDecoder decoder;
    std::array<std::uint8_t, 4096> buf{};
    std::uint32_t seq = 0;
    for (;;) {
      boost::system::error_code ec;
      const std::size_t n = s.read_some(boost::asio::buffer(buf), ec);
      if (ec) return;
      std::span<const std::uint8_t> in(buf.data(), n);
      while (!in.empty()) {
        in = in.subspan(decoder.feed(in));
        if (decoder.status() != protocol::FrameDecoder::Status::kFrameReady) break;
        const auto d = protocol::decode(decoder.header(), decoder.payload());
        const auto reply = [&](const protocol::Message& m) {
          const auto bytes = protocol::encode(m, {seq++, 0, 0, minor_});
          boost::asio::write(s, boost::asio::buffer(bytes));
        };
        if (std::holds_alternative<protocol::Hello>(d.message)) {
          protocol::Welcome w;
          w.version = {1, minor_};
          w.control_period_ns = 1'000'000;
          w.environment_name = "scalpel_skin";
          reply(w);
        } else if (std::holds_alternative<protocol::ForceDemand>(d.message)) {
          demand_lengths.push_back(decoder.header().payload_length);
          protocol::EnvFeedback fb;
          fb.echo_sequence = decoder.header().sequence;
          reply(fb);
        } else {
          return;  // Bye
        }
        decoder.next();
      }
    }
  }
  std::uint8_t minor_;
  boost::asio::io_context io_;
  boost::asio::ip::tcp::acceptor acceptor_;
  std::thread thread_;
};

}  // namespace forcelink::testing
