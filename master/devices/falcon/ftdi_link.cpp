#include "master/devices/falcon/ftdi_link.hpp"

#include <libusb.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <utility>

#include "common/error.hpp"

namespace forcelink::master::falcon {

namespace {
// FTDI vendor requests (host → device, vendor type, recipient device; wIndex 0 is the only port).
constexpr std::uint8_t kRequestType = 0x40;  // vendor request, to the device, host to device
constexpr std::uint8_t kReset = 0, kModemControl = 1, kFlowControl = 2, kBaudRate = 3, kLineData = 4,
                       kLatencyTimer = 9;
constexpr std::uint16_t kPurgeRx = 1, kPurgeTx = 2;
constexpr std::uint16_t kDtrMask = 0x0100, kRtsMask = 0x0200;
constexpr unsigned char kEndpointOut = 0x02, kEndpointIn = 0x81;
constexpr int kControlTimeoutMs = 1000;
constexpr std::size_t kMaxPacket = 64, kStatusBytes = 2;
constexpr const char* kUdevHint =
    "install the udev rule: sudo cp configs/udev/99-forcelink-falcon.rules /etc/udev/rules.d/ && sudo "
    "udevadm control --reload-rules, then plug the Falcon in again (docs/DEVICES.md)";

std::string node_of(libusb_device* d) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "/dev/bus/usb/%03d/%03d", libusb_get_bus_number(d),
                libusb_get_device_address(d));
  return buf;
}

std::string path_of(libusb_device* d) {
  std::array<std::uint8_t, 8> ports{};
  const int n = libusb_get_port_numbers(d, ports.data(), static_cast<int>(ports.size()));
  std::string path = std::to_string(libusb_get_bus_number(d));
  for (int i = 0; i < n; ++i) {
    path.push_back(i == 0 ? '-' : '.');
    path.append(std::to_string(ports[i]));
  }
  return path;
}

std::string problem_of(int error, const std::string& node) {
  switch (error) {
    case LIBUSB_ERROR_ACCESS:
      return "permission denied on " + node + ": " + kUdevHint;
    case LIBUSB_ERROR_BUSY:
      return "claimed by another process (another forcelink-master or a Falcon driver?): stop it first";
    case LIBUSB_ERROR_NO_DEVICE:
      return "it went away while being opened (unplugged?)";
    default:
      return std::string("libusb: ") + libusb_error_name(error);
  }
}

struct Context {
  libusb_context* ctx = nullptr;
  Context() {
    if (const int r = libusb_init(&ctx); r != 0)
      throw DeviceError(std::string("libusb could not start: ") + libusb_error_name(r));
  }
  ~Context() {
    if (ctx) libusb_exit(ctx);
  }
  libusb_context* release() { return std::exchange(ctx, nullptr); }
};

struct DeviceList {
  libusb_device** list = nullptr;
  ssize_t size = 0;
  explicit DeviceList(libusb_context* ctx) : size(libusb_get_device_list(ctx, &list)) {
    if (size < 0)
      throw DeviceError(std::string("libusb could not list devices: ") +
                        libusb_error_name(static_cast<int>(size)));
  }
  ~DeviceList() { libusb_free_device_list(list, 1); }
  /// The Falcons, in bus order.
  [[nodiscard]] std::vector<libusb_device*> falcons() const {
    std::vector<libusb_device*> out;
    for (ssize_t i = 0; i < size; ++i) {
      libusb_device_descriptor d{};
      if (libusb_get_device_descriptor(list[i], &d) == 0 && d.idVendor == kFalconVendorId &&
          d.idProduct == kFalconProductId)
        out.push_back(list[i]);
    }
    std::sort(out.begin(), out.end(),
              [](libusb_device* a, libusb_device* b) { return path_of(a) < path_of(b); });
    return out;
  }
};

std::string serial_of(libusb_device_handle* h, libusb_device* d) {
  libusb_device_descriptor desc{};
  if (libusb_get_device_descriptor(d, &desc) != 0 || desc.iSerialNumber == 0) return "";
  unsigned char buf[128];
  const int n = libusb_get_string_descriptor_ascii(h, desc.iSerialNumber, buf, sizeof buf);
  return n > 0 ? std::string(reinterpret_cast<char*>(buf), static_cast<std::size_t>(n)) : "";
}

/// Opens and claims interface 0; 0 or a libusb error.
int open_and_claim(libusb_device* d, libusb_device_handle** h) {
  if (const int r = libusb_open(d, h); r != 0) return r;
  libusb_set_auto_detach_kernel_driver(*h, 1);
  if (const int r = libusb_claim_interface(*h, 0); r != 0) {
    libusb_close(*h);
    *h = nullptr;
    return r;
  }
  return 0;
}
}  // namespace

std::vector<FalconOnBus> list_falcons() {
  Context context;
  DeviceList devices(context.ctx);
  std::vector<FalconOnBus> out;
  for (libusb_device* d : devices.falcons()) {
    FalconOnBus f;
    f.index = static_cast<int>(out.size());
    f.path = path_of(d);
    f.node = node_of(d);
    libusb_device_handle* h = nullptr;
    if (const int r = open_and_claim(d, &h); r != 0) {
      f.problem = problem_of(r, f.node);
    } else {
      f.serial = serial_of(h, d);
      libusb_release_interface(h, 0);
      libusb_close(h);
    }
    out.push_back(f);
  }
  return out;
}

FtdiLink::FtdiLink(int index, const std::string& serial) {
  open(index, serial);
}

void FtdiLink::reopen() {
  close();
  lost_ = false;
  open(serial_.empty() ? index_ : 0, serial_);
}

void FtdiLink::open(int index, const std::string& serial) {
  Context context;
  DeviceList devices(context.ctx);
  const auto falcons = devices.falcons();
  if (falcons.empty())
    throw DeviceError(
        "no Novint Falcon (USB 0403:cb48) found: is it plugged in and powered? (forcelink-master "
        "--list-devices)");
  std::string tried;
  for (std::size_t i = 0; i < falcons.size(); ++i) {
    const bool by_serial = !serial.empty();
    if (!by_serial && static_cast<int>(i) != index) continue;
    libusb_device_handle* h = nullptr;
    const int r = open_and_claim(falcons[i], &h);
    if (r != 0) {
      if (!by_serial)
        throw DeviceError("Falcon " + std::to_string(index) + " at " + node_of(falcons[i]) + ": " +
                          problem_of(r, node_of(falcons[i])));
      tried += "; " + node_of(falcons[i]) + ": " + problem_of(r, node_of(falcons[i]));
      continue;
    }
    const std::string found_serial = serial_of(h, falcons[i]);
    if (by_serial && found_serial != serial) {
      libusb_release_interface(h, 0);
      libusb_close(h);
      continue;
    }
    handle_ = h;
    index_ = static_cast<int>(i);
    serial_ = found_serial;
    description_ = "Falcon " + std::to_string(i) + " at " + path_of(falcons[i]) + " (" + node_of(falcons[i]) +
                   (found_serial.empty() ? "" : ", serial " + found_serial) + ")";
    context_ = context.release();
    return;
  }
  if (!serial.empty())
    throw DeviceError("no Falcon with serial number '" + serial + "' among the " +
                      std::to_string(falcons.size()) + " found" + tried);
  throw DeviceError("device_index " + std::to_string(index) + ": only " + std::to_string(falcons.size()) +
                    " Falcon(s) found (indices from 0)");
}

FtdiLink::~FtdiLink() {
  close();
}

void FtdiLink::close() noexcept {
  if (handle_) {
    if (!lost_) libusb_release_interface(handle_, 0);
    libusb_close(handle_);
    handle_ = nullptr;
  }
  if (context_) libusb_exit(std::exchange(context_, nullptr));
}

void FtdiLink::fail(int error, const std::string& what) {
  if (error == LIBUSB_ERROR_NO_DEVICE || error == LIBUSB_ERROR_IO || error == LIBUSB_ERROR_PIPE) lost_ = true;
  throw DeviceError(description_ + ": " + what + " failed: " + libusb_error_name(error) +
                    (lost_ ? " (device lost: unplugged or powered off?)" : ""));
}

void FtdiLink::control(std::uint8_t request, std::uint16_t value, const char* what) {
  if (lost_) fail(LIBUSB_ERROR_NO_DEVICE, what);
  const int r =
      libusb_control_transfer(handle_, kRequestType, request, value, 0, nullptr, 0, kControlTimeoutMs);
  if (r < 0) fail(r, what);
}

void FtdiLink::purge() {
  control(kReset, kPurgeRx, "purging the receive buffer");
  control(kReset, kPurgeTx, "purging the transmit buffer");
}
void FtdiLink::set_latency_ms(int ms) {
  control(kLatencyTimer, static_cast<std::uint16_t>(ms), "setting the latency timer");
}
void FtdiLink::set_baud_divisor(std::uint16_t divisor) {
  control(kBaudRate, divisor, "setting the baud rate");
}
void FtdiLink::set_line_8n1() {
  control(kLineData, 8, "setting 8N1");
  control(kFlowControl, 0, "disabling flow control");
}
void FtdiLink::set_dtr(bool high) {
  control(kModemControl, static_cast<std::uint16_t>(kDtrMask | (high ? 1 : 0)), "setting DTR");
}
void FtdiLink::set_rts(bool high) {
  control(kModemControl, static_cast<std::uint16_t>(kRtsMask | (high ? 2 : 0)), "setting RTS");
}

void FtdiLink::write(std::span<const std::uint8_t> bytes, int timeout_ms) {
  if (lost_) fail(LIBUSB_ERROR_NO_DEVICE, "writing");
  int sent = 0;
  const int r =
      libusb_bulk_transfer(handle_, kEndpointOut, const_cast<unsigned char*>(bytes.data()),
                           static_cast<int>(bytes.size()), &sent, static_cast<unsigned>(timeout_ms));
  if (r != 0) fail(r, "writing " + std::to_string(bytes.size()) + " bytes");
  if (static_cast<std::size_t>(sent) != bytes.size()) fail(LIBUSB_ERROR_TIMEOUT, "writing (short write)");
}

std::size_t FtdiLink::read(std::span<std::uint8_t> out, int timeout_ms) {
  if (lost_) fail(LIBUSB_ERROR_NO_DEVICE, "reading");
  std::array<unsigned char, kMaxPacket> packet{};
  int got = 0;
  const int r = libusb_bulk_transfer(handle_, kEndpointIn, packet.data(), static_cast<int>(packet.size()),
                                     &got, static_cast<unsigned>(timeout_ms));
  if (r == LIBUSB_ERROR_TIMEOUT && got == 0) return 0;
  if (r != 0) fail(r, "reading");
  if (got <= static_cast<int>(kStatusBytes)) return 0;
  const std::size_t n = std::min(out.size(), static_cast<std::size_t>(got) - kStatusBytes);
  std::memcpy(out.data(), packet.data() + kStatusBytes, n);
  return n;
}

}  // namespace forcelink::master::falcon
