#pragma once
// The Falcon's USB side, an FTDI FT232-type USB-serial chip, as FTDI documents it (AN232B-04, "Data
// Throughput, Latency and Handshaking"; the vendor requests as libftdi and libnifalcon's FalconCommLibUSB
// name them): vendor requests set the serial line (0 reset/purge, 1 modem control: DTR, RTS; 2 flow
// control; 3 baud divisor; 4 line settings; 9 latency timer [ms]). The chip sends the host a bulk IN
// packet — two modem-status bytes, then up to 62 data bytes — when 62 data bytes wait, or when its latency
// timer (16 ms at power-up, 1–255 ms as the host sets it) has run since it last sent one: a short reply
// waits for the timer. Bytes from the microcontroller arrive after their time on the serial line (10 bits a
// byte, 8N1) at the chip's baud rate. Times are physical (steady_clock).
#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

namespace forcelink::falcon_sim {

using Clock = std::chrono::steady_clock;

class FtdiChip {
 public:
  static constexpr std::size_t kMaxPacket = 64;  ///< full-speed bulk packet: 2 status + 62 data bytes
  static constexpr int kPowerUpLatencyMs = 16;

  /// A vendor request (type 0x40). Returns true when `request` is one the chip knows.
  bool control(std::uint8_t request, std::uint16_t value);

  /// [baud] the serial line's rate for the divisor last set (3 MHz / divisor, with its sub-integer bits).
  [[nodiscard]] double baud() const;
  [[nodiscard]] std::uint16_t baud_divisor() const { return divisor_; }
  [[nodiscard]] bool dtr() const { return dtr_; }
  [[nodiscard]] int latency_ms() const { return latency_ms_; }
  /// DTR went from low to high since the last call (the microcontroller's reset line).
  bool take_dtr_rise();

  /// The host wrote `n` bytes: when the last of them reaches the microcontroller.
  Clock::time_point host_bytes_arrive(std::size_t n, Clock::time_point now);
  /// The microcontroller starts sending `bytes` at `from`: each is ready for the host when it has crossed.
  void device_sends(const std::vector<std::uint8_t>& bytes, Clock::time_point from);

  /// The bulk IN packet the chip answers now (status bytes first, at most `room` bytes), or nothing yet
  /// (the host's request waits: a NAK on a real bus).
  [[nodiscard]] std::optional<std::vector<std::uint8_t>> in_packet(std::size_t room, Clock::time_point now);
  /// IN packets sent with data, and with none (the latency timer ran out before any byte was ready).
  [[nodiscard]] std::uint64_t data_packets() const { return data_packets_; }
  [[nodiscard]] std::uint64_t empty_packets() const { return empty_packets_; }

 private:
  struct Pending {
    std::uint8_t byte;
    Clock::time_point ready;
  };
  [[nodiscard]] Clock::duration byte_time() const;

  std::uint16_t divisor_ = 0x4138;  // 9600 baud: the chip's default
  bool dtr_ = false, dtr_rose_ = false;
  int latency_ms_ = kPowerUpLatencyMs;
  std::deque<Pending> to_host_;
  Clock::time_point last_in_sent_{};  // the latency timer runs from here
  std::uint64_t data_packets_ = 0, empty_packets_ = 0;
  Clock::time_point tx_free_{}, rx_free_{};  // when each direction of the serial line is next idle
};

}  // namespace forcelink::falcon_sim
