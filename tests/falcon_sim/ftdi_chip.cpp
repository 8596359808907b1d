#include "tests/falcon_sim/ftdi_chip.hpp"

#include <algorithm>

namespace forcelink::falcon_sim {

namespace {
// What an idle FT232 reports in its two status bytes: CTS and DSR high; transmitter empty.
constexpr std::uint8_t kModemStatus[2] = {0x31, 0x60};
constexpr std::size_t kMaxData = FtdiChip::kMaxPacket - sizeof kModemStatus;
}  // namespace

bool FtdiChip::control(std::uint8_t request, std::uint16_t value) {
  switch (request) {
    case 0:  // reset (0), purge the chip's receive buffer (1: bytes for the host), its transmit buffer (2)
      if (value == 0 || value == 1) to_host_.clear();
      return true;
    case 1:  // modem control: high byte which lines change, low byte their levels (DTR bit 0, RTS bit 1)
      if (value & 0x0100) {
        const bool high = (value & 0x01) != 0;
        dtr_rose_ = dtr_rose_ || (high && !dtr_);
        dtr_ = high;
      }
      return true;
    case 2:  // flow control
    case 4:  // data bits, parity, stop bits
      return true;
    case 3:
      divisor_ = value;
      return true;
    case 9:  // the latency timer, 1–255 ms (a 0 is taken as 1)
      latency_ms_ = std::clamp(value & 0xFF, 1, 255);
      return true;
    default:
      return false;
  }
}

double FtdiChip::baud() const {
  // AN232B-05: the low 14 bits divide 3 MHz; bits 14–15 add an eighth-step fraction; 0 and 1 are special.
  const unsigned whole = divisor_ & 0x3FFF;
  static constexpr double kFraction[4] = {0.0, 0.5, 0.25, 0.125};
  if (whole == 0) return 3e6;
  if (whole == 1) return 2e6;
  return 3e6 / (whole + kFraction[divisor_ >> 14]);
}

bool FtdiChip::take_dtr_rise() {
  const bool rose = dtr_rose_;
  dtr_rose_ = false;
  return rose;
}

Clock::duration FtdiChip::byte_time() const {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(10.0 / baud()));
}

Clock::time_point FtdiChip::host_bytes_arrive(std::size_t n, Clock::time_point now) {
  tx_free_ = std::max(tx_free_, now) + static_cast<long>(n) * byte_time();
  return tx_free_;
}

void FtdiChip::device_sends(const std::vector<std::uint8_t>& bytes, Clock::time_point from) {
  rx_free_ = std::max(rx_free_, from);
  for (const std::uint8_t b : bytes) {
    rx_free_ += byte_time();
    to_host_.push_back({b, rx_free_});
  }
}

std::optional<std::vector<std::uint8_t>> FtdiChip::in_packet(std::size_t room, Clock::time_point now) {
  if (room < sizeof kModemStatus) return std::nullopt;
  const std::size_t limit = std::min(room - sizeof kModemStatus, kMaxData);
  std::size_t ready = 0;
  while (ready < to_host_.size() && to_host_[ready].ready <= now) ++ready;
  const bool full = ready >= kMaxData;  // a full packet goes at once, whatever the timer
  const bool timer_expired = now - last_in_sent_ >= std::chrono::milliseconds(latency_ms_);
  if (!full && !timer_expired) return std::nullopt;
  std::vector<std::uint8_t> packet(std::begin(kModemStatus), std::end(kModemStatus));
  for (std::size_t k = 0; k < std::min(ready, limit); ++k) {
    packet.push_back(to_host_.front().byte);
    to_host_.pop_front();
  }
  last_in_sent_ = now;
  (packet.size() > sizeof kModemStatus ? data_packets_ : empty_packets_) += 1;
  return packet;
}

}  // namespace forcelink::falcon_sim
