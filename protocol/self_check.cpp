#include "protocol/self_check.hpp"

#include <string_view>

#include "protocol/codec.hpp"
#include "protocol/crc32c.hpp"

namespace forcelink::protocol {
namespace {

std::vector<Message> sample_messages() {
  Welcome w{{1, 0}, 42, 1'000'000, "scalpel_skin", {{"mass_kg", 0.05}}};
  EnvFeedback f;
  f.env_force_n = {-1.5, 0.25, 0.0};
  f.in_contact = true;
  f.depth_m = 0.003;
  f.slave_tick = 7;
  return {Hello{{1, 0}, Role::kController, Mode::kLockstep, 1000.0, "self-check"},
          w,
          Reject{RejectCode::kControllerBusy, "busy"},
          ForceDemand{{1, 2, 3}, {4, 5, 6}, {7, 8, 9}},
          f,
          Heartbeat{},
          Bye{"done"}};
}

bool round_trips_byte_by_byte(const Message& m) {
  const auto frame = encode(m, {5, 123, 0});
  FrameDecoder d;
  for (std::uint8_t b : frame) d.feed(std::span<const std::uint8_t>(&b, 1));
  if (d.status() != FrameDecoder::Status::kFrameReady) return false;
  const DecodeResult r = decode(d.header(), d.payload());
  return r.ok() && r.message == m && d.header().sequence == 5 && d.header().timestamp_ns == 123;
}

}  // namespace

std::vector<SelfCheckLine> self_check() {
  std::vector<SelfCheckLine> out;
  constexpr std::string_view kCheck = "123456789";
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(kCheck.data());
  out.push_back({"CRC-32C check value 0xE3069283",
                 crc32c(std::span<const std::uint8_t>(bytes, kCheck.size())) == 0xE3069283u});
  bool all = true;
  for (const auto& m : sample_messages()) all = all && round_trips_byte_by_byte(m);
  out.push_back({"every message type round-trips through the streaming decoder byte by byte", all});
  auto frame = encode(ForceDemand{}, {});
  frame.back() ^= 0x01;
  FrameDecoder d;
  d.feed(frame);
  out.push_back({"a corrupted frame is refused with 'bad CRC'", d.error() == ProtocolError::kBadCrc});
  return out;
}

}  // namespace forcelink::protocol
