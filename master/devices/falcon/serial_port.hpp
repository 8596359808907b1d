#pragma once
// The serial line to the Falcon's microcontroller as the firmware and its boot loader use it (the FTDI chip's
// settings, bytes out and in). FtdiLink is the real one, over libusb; the boot loader's tests put scripted
// loaders behind it (tests/falcon/firmware_test.cpp), so that each way an upload fails can be made to happen.
#include <cstdint>
#include <span>
#include <string>

namespace forcelink::master::falcon {

class SerialPort {
 public:
  virtual ~SerialPort() = default;
  virtual void purge() = 0;                 ///< drops what the chip holds, both ways
  virtual void set_latency_ms(int ms) = 0;  ///< how long the chip waits before sending a short IN packet
  virtual void set_baud_divisor(std::uint16_t divisor) = 0;
  virtual void set_line_8n1() = 0;  ///< 8 data bits, no parity, 1 stop bit, no flow control
  virtual void set_dtr(bool high) = 0;
  virtual void set_rts(bool high) = 0;
  virtual void write(std::span<const std::uint8_t> bytes, int timeout_ms) = 0;
  /// One read: the data bytes it brought (possibly none: the chip's latency timer ran out).
  virtual std::size_t read(std::span<std::uint8_t> out, int timeout_ms) = 0;
  /// Closes the device and opens the same one again: what a failed firmware upload does before its next try.
  virtual void reopen() = 0;
  [[nodiscard]] virtual const std::string& description() const = 0;
};

}  // namespace forcelink::master::falcon
