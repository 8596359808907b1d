#include "master/falcon/falcon_firmware.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iterator>

#include "common/error.hpp"
#include "master/falcon/falcon_packet.hpp"

namespace forcelink::master::falcon {

namespace {
using Clock = std::chrono::steady_clock;

/// Exactly `n` bytes within `timeout_ms`, or fewer if the device stays silent.
std::vector<std::uint8_t> read_bytes(FtdiLink& link, std::size_t n, int timeout_ms) {
  std::vector<std::uint8_t> got;
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  std::uint8_t buf[64];
  while (got.size() < n && Clock::now() < deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    const std::size_t k = link.read(buf, static_cast<int>(std::max<long long>(1, left)));
    got.insert(got.end(), buf, buf + k);
  }
  return got;
}

std::string hex(std::span<const std::uint8_t> b) {
  std::string s;
  char x[4];
  for (auto v : b) {
    std::snprintf(x, sizeof x, "%02x ", v);
    s += x;
  }
  if (!s.empty()) s.pop_back();
  return s;
}

/// Boot loader sync: DTR pulsed at 9600 baud, then "\nC\r" until it answers "\nD,\r".
void boot_loader_sync(FtdiLink& link) {
  link.purge();
  link.set_latency_ms(boot::kBootLatencyMs);
  link.set_baud_divisor(boot::kBootBaudDivisor);
  link.set_line_8n1();
  link.set_rts(false);
  link.set_dtr(false);
  link.set_dtr(true);
  constexpr int kTries = 20, kWaitMs = 50;
  for (int i = 0; i < kTries; ++i) {
    link.write(boot::kSync, 100);
    const auto got = read_bytes(link, sizeof boot::kSyncReply, kWaitMs);
    if (std::equal(got.begin(), got.end(), std::begin(boot::kSyncReply), std::end(boot::kSyncReply))) return;
  }
  throw DeviceError(link.description() + ": the boot loader did not answer in " +
                    std::to_string(kTries * kWaitMs / 1000.0).substr(0, 3) +
                    " s: is the Falcon's power supply plugged in? (USB power alone does not run it)");
}
}  // namespace

std::vector<std::uint8_t> read_firmware_file(const std::string& path) {
  const std::string where = "firmware_file " + path;
  if (path.empty())
    throw DeviceError(
        "firmware_file: not set, and the Falcon has no firmware running: name the firmware "
        "image that came with the Falcon's drivers (docs/DEVICES.md)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DeviceError(where + ": cannot be read (missing, or no permission)");
  std::vector<std::uint8_t> image{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (image.empty()) throw DeviceError(where + ": is empty");
  if (image.size() < sizeof boot::kImageMagic ||
      !std::equal(std::begin(boot::kImageMagic), std::end(boot::kImageMagic), image.begin()))
    throw DeviceError(where + ": not a Falcon firmware image (it begins " +
                      hex(std::span(image).first(std::min<std::size_t>(image.size(), 4))) + ", not aa 08)");
  if (image.size() < boot::kMinImageBytes)
    throw DeviceError(where + ": truncated (" + std::to_string(image.size()) +
                      " bytes; a Falcon image has at least " + std::to_string(boot::kMinImageBytes) + ")");
  if (image.size() > boot::kMaxImageBytes)
    throw DeviceError(where + ": too large for a Falcon image (" + std::to_string(image.size()) + " bytes)");
  return image;
}

void enter_firmware_mode(FtdiLink& link) {
  link.set_latency_ms(boot::kFirmwareLatencyMs);
  link.set_baud_divisor(boot::kFirmwareBaudDivisor);
  link.purge();
}

bool firmware_answers(FtdiLink& link) {
  const Packet quiet = encode(Command{});
  PacketStream<Status> stream(&decode_status);
  for (int i = 0; i < 10; ++i) {
    link.write(quiet, 100);
    const auto got = read_bytes(link, kPacketSize, 20);
    bool answered = false;
    stream.feed(got, [&](const Status&) { answered = true; });
    if (answered) return true;
  }
  return false;
}

void upload_firmware(FtdiLink& link, std::span<const std::uint8_t> image) {
  boot_loader_sync(link);
  link.set_dtr(false);
  link.set_baud_divisor(boot::kUploadBaudDivisor);
  link.write(std::span(&boot::kStartUpload, 1), 100);
  const auto ack = read_bytes(link, 1, 1000);
  if (ack.size() != 1 || ack[0] != boot::kStartUpload)
    throw DeviceError(link.description() + ": the boot loader did not accept the upload (answered '" +
                      hex(ack) + "')");
  for (std::size_t at = 0; at < image.size(); at += boot::kBlockBytes) {
    const auto block = image.subspan(at, std::min(boot::kBlockBytes, image.size() - at));
    link.write(block, 1000);
    const auto echo = read_bytes(link, block.size(), 1000);
    if (!std::equal(echo.begin(), echo.end(), block.begin(), block.end()))
      throw DeviceError(link.description() + ": firmware upload failed at byte " + std::to_string(at) +
                        " of " + std::to_string(image.size()) + " (the boot loader echoed " +
                        std::to_string(echo.size()) + " bytes that differ)");
  }
  enter_firmware_mode(link);
  if (!firmware_answers(link))
    throw DeviceError(link.description() +
                      ": the firmware did not answer after the upload: the file is not "
                      "the Falcon's firmware, or is incomplete");
}

}  // namespace forcelink::master::falcon
