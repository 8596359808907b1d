#pragma once
// The FTDI USB-serial chip inside the Falcon, driven through libusb (docs/DEVICES.md, "USB"): vendor
// control requests set the serial line (baud divisor, 8N1, no flow control, DTR/RTS, latency timer, purge);
// bulk endpoint 0x02 carries bytes out, 0x81 brings them in, each IN packet led by two modem-status bytes
// that read() strips. A Falcon is found by its USB ids 0403:cb48 and told apart by index or serial number.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "master/devices/falcon/serial_port.hpp"

struct libusb_context;
struct libusb_device_handle;

namespace forcelink::master::falcon {

inline constexpr std::uint16_t kFalconVendorId = 0x0403;
inline constexpr std::uint16_t kFalconProductId = 0xcb48;

/// One Falcon on the bus, as --list-devices shows it.
struct FalconOnBus {
  int index = 0;        ///< among the Falcons found, in bus order
  std::string path;     ///< bus and port numbers, e.g. "1-2.3" (stable while it stays in that socket)
  std::string node;     ///< the device node, /dev/bus/usb/BBB/DDD
  std::string serial;   ///< empty when it could not be read
  std::string problem;  ///< empty when it can be opened; else why not and what to do
};

/// The Falcons libusb sees, each opened once to read its serial number and to learn whether it can be.
std::vector<FalconOnBus> list_falcons();

class FtdiLink final : public SerialPort {
 public:
  /// Opens the Falcon with this serial number (if not empty) or else the index-th one; throws DeviceError
  /// saying why not (none found, permission denied → the udev rule, claimed by another process).
  FtdiLink(int index, const std::string& serial);
  ~FtdiLink() override;
  FtdiLink(const FtdiLink&) = delete;
  FtdiLink& operator=(const FtdiLink&) = delete;

  void purge() override;
  void set_latency_ms(int ms) override;
  void set_baud_divisor(std::uint16_t divisor) override;
  void set_line_8n1() override;
  void set_dtr(bool high) override;
  void set_rts(bool high) override;
  void write(std::span<const std::uint8_t> bytes, int timeout_ms) override;
  /// One bulk IN transfer: the data bytes it brought (possibly none: the chip's latency timer ran out).
  std::size_t read(std::span<std::uint8_t> out, int timeout_ms) override;
  /// Releases and closes it, then opens the same Falcon again (by its serial number if it has one, else by
  /// its index); throws DeviceError as the constructor does.
  void reopen() override;

  /// The device is gone (unplugged, powered off): every later call throws.
  [[nodiscard]] bool lost() const { return lost_; }
  [[nodiscard]] const std::string& description() const override { return description_; }

 private:
  void open(int index, const std::string& serial);
  void close() noexcept;
  void control(std::uint8_t request, std::uint16_t value, const char* what);
  [[noreturn]] void fail(int libusb_error, const std::string& what);

  libusb_context* context_ = nullptr;
  libusb_device_handle* handle_ = nullptr;
  std::string description_;
  int index_ = 0;       // what open() chose it by, for reopen()
  std::string serial_;  // its serial number (empty: none read)
  bool lost_ = false;
};

}  // namespace forcelink::master::falcon
