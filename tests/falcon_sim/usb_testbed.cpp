#include "tests/falcon_sim/usb_testbed.hpp"

#include <linux/usbdevice_fs.h>
#include <sys/ioctl.h>
#include <umockdev.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <deque>

#include "tests/support/umockdev.hpp"

namespace forcelink::falcon_sim {

namespace {
constexpr std::uint16_t kVendorId = 0x0403;   // FTDI
constexpr std::uint16_t kProductId = 0xcb48;  // the Falcon's own product id on FTDI's vendor id (libnifalcon)

std::vector<std::uint8_t> descriptors() {
  constexpr auto vid = kVendorId, pid = kProductId;
  return {18, 1, 0x00, 0x02, 0, 0, 0, 8, vid & 0xFF, vid >> 8, pid & 0xFF, pid >> 8, 0x00, 0x06, 1, 2, 3, 1,
          // one configuration: one vendor-specific interface, bulk IN 0x81 and bulk OUT 0x02, 64 bytes each
          9, 2, 32, 0, 1, 1, 0, 0xC0, 0, 9, 4, 0, 0, 2, 0xff, 0xff, 0xff, 2, 7, 5, 0x81, 2, 64, 0, 0, 7, 5,
          0x02, 2, 64, 0, 0};
}

std::vector<std::uint8_t> string_descriptor(const std::string& s) {
  std::vector<std::uint8_t> d{static_cast<std::uint8_t>(2 + 2 * s.size()), 3};
  for (char c : s) d.insert(d.end(), {static_cast<std::uint8_t>(c), 0});
  return d;
}

struct Urb {
  UMockdevIoctlClient* client;
  UMockdevIoctlData* urb;  // a reference each
  UMockdevIoctlData* buffer;
  [[nodiscard]] usbdevfs_urb& fields() const { return *reinterpret_cast<usbdevfs_urb*>(urb->data); }
};
}  // namespace

/// One simulated Falcon's USB side: what its node's ioctl handler works on (on umockdev's worker thread,
/// under `mutex`).
class UsbFalcon : public testing::HandlerState {
 public:
  UsbFalcon(SimulatedFalconConfig config, std::shared_ptr<master::Device> hand, std::string serial_number)
      : falcon(std::move(config), std::move(hand)), serial(std::move(serial_number)) {}
  ~UsbFalcon() {
    for (auto* list : {&in_flight_, &done_})
      for (auto& u : *list) release(u);
  }
  UsbFalcon(const UsbFalcon&) = delete;
  UsbFalcon& operator=(const UsbFalcon&) = delete;

  /// Its cable pulled (under `mutex`): the transfers in flight end as shut down, later requests fail.
  void unplug() {
    unplugged_ = true;
    for (auto& u : in_flight_) {
      u.fields().status = -ESHUTDOWN;
      u.fields().actual_length = 0;
      done_.push_back(u);
    }
    in_flight_.clear();
  }

  static gboolean on_ioctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, gpointer data) {
    auto& me = testing::IoctlHandler<UsbFalcon>::state_of(data);
    std::lock_guard lock(me.mutex);
    if (me.detached)  // its test bed has let go: the hand may be gone
      complete(client, -1, ENODEV);
    else
      me.handle(client);
    return TRUE;
  }
  static void on_vanished(UMockdevIoctlBase*, UMockdevIoctlClient* client, gpointer data) {
    auto& me = testing::IoctlHandler<UsbFalcon>::state_of(data);
    std::lock_guard lock(me.mutex);
    for (auto* list : {&me.in_flight_, &me.done_})
      std::erase_if(*list, [&](Urb& u) { return u.client == client && (release(u), true); });
  }

  SimulatedFalcon falcon;
  const std::string serial;
  bool claimed_elsewhere = false;

 private:
  static void release(Urb& u) {
    g_object_unref(u.buffer);
    g_object_unref(u.urb);
  }
  static void complete(UMockdevIoctlClient* client, long result, int error) {
    umockdev_ioctl_client_complete(client, result, error);
  }

  void handle(UMockdevIoctlClient* client) {
    const unsigned long request = umockdev_ioctl_client_get_request(client);
    UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
    if (unplugged_ && request != USBDEVFS_REAPURB && request != USBDEVFS_REAPURBNDELAY)
      return complete(client, -1, ENODEV);
    const std::size_t size = _IOC_SIZE(request);
    UMockdevIoctlData* data = size > 0 ? testing::resolve(arg, 0, size) : nullptr;
    if (size > 0 && !data) return complete(client, -1, EFAULT);
    switch (request) {
      case USBDEVFS_GET_CAPABILITIES:
        *reinterpret_cast<std::uint32_t*>(data->data) =
            USBDEVFS_CAP_BULK_CONTINUATION | USBDEVFS_CAP_NO_PACKET_SIZE_LIM |
            USBDEVFS_CAP_REAP_AFTER_DISCONNECT | USBDEVFS_CAP_ZERO_PACKET;
        return complete(client, 0, 0);
      case USBDEVFS_CLAIMINTERFACE:
      case USBDEVFS_DISCONNECT_CLAIM:  // no kernel driver to disconnect first
        return complete(client, claimed_elsewhere ? -1 : 0, claimed_elsewhere ? EBUSY : 0);
      case USBDEVFS_RELEASEINTERFACE:  // the host closes the device
        falcon.host_released();
        return complete(client, 0, 0);
      case USBDEVFS_SETINTERFACE:
      case USBDEVFS_CLEAR_HALT:
      case USBDEVFS_RESET:
        return complete(client, 0, 0);
      case USBDEVFS_GETDRIVER:
      case USBDEVFS_IOCTL:
        return complete(client, -1, ENODATA);  // no kernel driver holds it
      case USBDEVFS_SUBMITURB:
        return submit(client, data);
      case USBDEVFS_REAPURB:
      case USBDEVFS_REAPURBNDELAY:
        return reap(client, data);
      case USBDEVFS_DISCARDURB:
        return discard(client, reinterpret_cast<std::uintptr_t>(*reinterpret_cast<void**>(arg->data)));
      default:
        if (std::getenv("FORCELINK_FALCON_SIM_DEBUG"))
          std::fprintf(stderr, "falcon sim: ioctl 0x%lx not handled\n", request);
        return complete(client, -1, ENOTTY);
    }
  }

  void submit(UMockdevIoctlClient* client, UMockdevIoctlData* data) {
    auto& f = *reinterpret_cast<usbdevfs_urb*>(data->data);
    UMockdevIoctlData* buffer =
        testing::resolve(data, offsetof(usbdevfs_urb, buffer), static_cast<std::size_t>(f.buffer_length));
    if (!buffer) return complete(client, -1, EFAULT);
    Urb u{client, static_cast<UMockdevIoctlData*>(g_object_ref(data)),
          static_cast<UMockdevIoctlData*>(g_object_ref(buffer))};
    f.status = 0;
    f.actual_length = 0;
    if (f.type == USBDEVFS_URB_TYPE_CONTROL) {
      f.status = control_transfer(buffer->data, f.buffer_length, f.actual_length);
      done_.push_back(u);
    } else if (f.type == USBDEVFS_URB_TYPE_BULK && f.endpoint == 0x02) {
      falcon.from_host(
          std::span<const std::uint8_t>(buffer->data, static_cast<std::size_t>(f.buffer_length)));
      f.actual_length = f.buffer_length;
      done_.push_back(u);
    } else if (f.type == USBDEVFS_URB_TYPE_BULK && f.endpoint == 0x81) {
      in_flight_.push_back(u);
    } else {
      release(u);
      return complete(client, -1, EINVAL);
    }
    complete(client, 0, 0);
  }

  /// A control request; returns the URB's status, sets the bytes it returns after the 8-byte setup.
  int control_transfer(std::uint8_t* b, int length, int& actual) {
    if (length < 8) return -EINVAL;
    const std::uint8_t type = b[0], request = b[1];
    const std::uint16_t value = static_cast<std::uint16_t>(b[2] | b[3] << 8);
    const int want = b[6] | b[7] << 8;
    if (type == 0x40)  // FTDI vendor request
      return falcon.control(request, value) ? 0 : -EPIPE;
    if (type == 0x80 && request == 6) {  // GET_DESCRIPTOR
      std::vector<std::uint8_t> d;
      const int kind = value >> 8, index = value & 0xFF;
      const auto all = descriptors();
      if (kind == 1)
        d.assign(all.begin(), all.begin() + 18);
      else if (kind == 2)
        d.assign(all.begin() + 18, all.end());
      else if (kind == 3 && index == 0)
        d = {4, 3, 0x09, 0x04};  // English (US)
      else if (kind == 3 && index == 1)
        d = string_descriptor("Novint Technologies Inc.");
      else if (kind == 3 && index == 2)
        d = string_descriptor("FALCON HAPTIC");
      else if (kind == 3 && index == 3)
        d = string_descriptor(serial);
      else
        return -EPIPE;
      actual = std::min({want, length - 8, static_cast<int>(d.size())});
      std::memcpy(b + 8, d.data(), static_cast<std::size_t>(actual));
      return 0;
    }
    return -EPIPE;  // a stall, as the chip answers requests it does not know
  }

  /// Completes the IN transfers the chip answers now (its data and latency timer decide, ftdi_chip.hpp).
  void service_in() {
    while (!in_flight_.empty()) {
      Urb& u = in_flight_.front();
      const auto packet = falcon.in_packet(static_cast<std::size_t>(u.fields().buffer_length));
      if (!packet) return;
      std::memcpy(u.buffer->data, packet->data(), packet->size());
      u.fields().actual_length = static_cast<int>(packet->size());
      done_.push_back(u);
      in_flight_.pop_front();
    }
  }

  void reap(UMockdevIoctlClient* client, UMockdevIoctlData* data) {
    if (!unplugged_) service_in();
    for (auto it = done_.begin(); it != done_.end(); ++it) {
      if (it->client != client) continue;
      Urb u = *it;
      done_.erase(it);
      umockdev_ioctl_data_set_ptr(data, 0, u.urb);
      release(u);
      return complete(client, 0, 0);
    }
    complete(client, -1, unplugged_ ? ENODEV : EAGAIN);
  }

  void discard(UMockdevIoctlClient* client, std::uintptr_t address) {
    for (auto it = in_flight_.begin(); it != in_flight_.end(); ++it) {
      if (it->client != client || it->urb->client_addr != address) continue;
      it->fields().status = -ENOENT;
      done_.push_back(*it);
      in_flight_.erase(it);
      return complete(client, 0, 0);
    }
    complete(client, -1, EINVAL);
  }

  std::deque<Urb> in_flight_, done_;
  bool unplugged_ = false;
};

/// A Falcon plugged in: its sysfs entry and its node /dev/bus/usb/001/NNN, whose ioctls umockdev routes to
/// its handler.
class FalconNode {
 public:
  FalconNode(SimulatedFalconConfig config, std::shared_ptr<master::Device> hand, std::string serial,
             int devnum)
      : handler(std::make_shared<UsbFalcon>(std::move(config), std::move(hand), std::move(serial))),
        devnum_(devnum) {
    char node[64];
    std::snprintf(node, sizeof node, "/dev/bus/usb/001/%03d", devnum);
    node_ = node;
    handler.connect("handle-ioctl", G_CALLBACK(&UsbFalcon::on_ioctl));
    handler.connect("client-vanished", G_CALLBACK(&UsbFalcon::on_vanished));
  }

  void plug(UMockdevTestbed* tb) {
    const std::string name = "1-" + std::to_string(devnum_ - 1);  // bus 1, port n: as the kernel names it
    char* sys = umockdev_testbed_add_device(
        tb, "usb", name.c_str(), nullptr, "idVendor", "0403", "idProduct", "cb48", "busnum", "1\n", "devnum",
        (std::to_string(devnum_) + "\n").c_str(), "speed", "12\n", "serial", falcon().serial.c_str(),
        "bConfigurationValue", "1", "dev", ("189:" + std::to_string(devnum_ - 1)).c_str(), nullptr, "DEVNAME",
        node_.c_str(), "DEVTYPE", "usb_device", nullptr);
    sysfs_ = sys;
    g_free(sys);
    auto d = descriptors();
    umockdev_testbed_set_attribute_binary(tb, sysfs_.c_str(), "descriptors", d.data(),
                                          static_cast<gssize>(d.size()));
    node_file_ = testing::attach_node(tb, node_, handler.get(), "Falcon");
  }

  void unplug(UMockdevTestbed* tb) {
    std::lock_guard lock(falcon().mutex);
    falcon().unplug();
    umockdev_testbed_remove_device(tb, sysfs_.c_str());
    ::unlink(node_file_.c_str());
  }

  [[nodiscard]] UsbFalcon& falcon() const { return handler.state(); }

  testing::IoctlHandler<UsbFalcon> handler;

 private:
  int devnum_;
  std::string node_, node_file_, sysfs_;
};

FalconTestbed::FalconTestbed() : testbed_(umockdev_testbed_new()) {}

FalconTestbed::~FalconTestbed() {
  falcons_.clear();  // first: from here on no request reaches a hand
  g_object_unref(testbed_);
}

std::size_t FalconTestbed::add(SimulatedFalconConfig config, std::shared_ptr<master::Device> hand,
                               const std::string& serial) {
  const int devnum = static_cast<int>(falcons_.size()) + 2;
  falcons_.push_back(std::make_unique<FalconNode>(std::move(config), std::move(hand), serial, devnum));
  falcons_.back()->plug(testbed_);
  return falcons_.size() - 1;
}

void FalconTestbed::unplug(std::size_t index) {
  falcons_.at(index)->unplug(testbed_);
}
void FalconTestbed::set_claimed_elsewhere(std::size_t index, bool claimed) {
  std::lock_guard lock(mutex_of(index));
  falcons_.at(index)->falcon().claimed_elsewhere = claimed;
}
std::mutex& FalconTestbed::mutex_of(std::size_t index) {
  return falcons_.at(index)->falcon().mutex;
}
SimulatedFalcon& FalconTestbed::falcon_of(std::size_t index) {
  return falcons_.at(index)->falcon().falcon;
}

std::string FalconTestbed::root() const {
  return testing::root_of(testbed_);
}

std::vector<std::uint8_t> synthetic_firmware(std::size_t bytes) {
  std::vector<std::uint8_t> image(bytes);
  std::uint32_t x = 0x12345678;
  for (auto& b : image) {
    x = x * 1664525u + 1013904223u;
    b = static_cast<std::uint8_t>(x >> 24);
  }
  // Novint's images (libnifalcon's firmware/*.bin) begin aa 08: the key of a TMS320 boot table, 8-bit.
  image[0] = 0xaa;
  image[1] = 0x08;
  return image;
}

}  // namespace forcelink::falcon_sim
