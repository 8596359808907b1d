#include "master/devices/falcon/falcon_firmware.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iterator>

#include <spdlog/spdlog.h>

#include "master/devices/falcon/falcon_packet.hpp"

namespace forcelink::master::falcon {

namespace {
using Clock = std::chrono::steady_clock;

/// Reads until `done(bytes so far)` or `timeout_ms` passes; what came.
template <class Done>
std::vector<std::uint8_t> read_until(SerialPort& port, int timeout_ms, Done&& done) {
  std::vector<std::uint8_t> got;
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  std::uint8_t buf[64];
  while (!done(got) && Clock::now() < deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    const std::size_t k = port.read(buf, static_cast<int>(std::max<long long>(1, left)));
    got.insert(got.end(), buf, buf + k);
  }
  return got;
}

/// Exactly `n` bytes within `timeout_ms`, or fewer if the device stays silent.
std::vector<std::uint8_t> read_bytes(SerialPort& port, std::size_t n, int timeout_ms) {
  return read_until(port, timeout_ms, [n](const std::vector<std::uint8_t>& got) { return got.size() >= n; });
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

bool ends_with_reply(std::span<const std::uint8_t> got) {
  constexpr std::size_t n = sizeof boot::kSyncReply;
  return got.size() >= n && std::equal(got.end() - n, got.end(), std::begin(boot::kSyncReply));
}

/// The end of `got` that is the start of a sync reply in either form (empty if none). The loader's 4
/// bytes take 4 ms at 9600 baud, and the chip sends what it has when its 16 ms latency timer fires: a
/// reply can straddle the end of one wait, and the loader, which answers one sync and then waits for
/// the upload's 'A', sends no other. So its first bytes are kept for the next wait, not taken for noise.
std::vector<std::uint8_t> reply_begun(std::span<const std::uint8_t> got) {
  constexpr std::size_t n = sizeof boot::kSyncReply;
  for (std::size_t k = std::min(got.size(), n); k > 0; --k) {
    const auto tail = got.last(k);
    const bool plain = k < n && std::equal(tail.begin(), tail.end(), std::begin(boot::kSyncReply));
    const bool zero = tail[0] == 0x00 && std::equal(tail.begin() + 1, tail.end(), std::begin(boot::kSyncReply));
    if (plain || zero) return {tail.begin(), tail.end()};
  }
  return {};
}

/// Boot loader sync: DTR pulsed at 9600 baud, then "\nC\r" until it answers "\nD,\r" in either form.
void boot_loader_sync(SerialPort& port, const FirmwareLoading& how) {
  port.purge();
  port.set_latency_ms(boot::kBootLatencyMs);
  port.set_baud_divisor(boot::kBootBaudDivisor);
  port.set_line_8n1();
  port.set_rts(false);
  port.set_dtr(false);
  port.set_dtr(true);
  std::vector<std::uint8_t> heard;  // the last answer that was no sync reply
  std::vector<std::uint8_t> begun;  // a reply's first bytes that ended the last wait (the rest comes later)
  for (int i = 0; i < how.sync_tries; ++i) {
    port.write(boot::kSync, 100);
    auto got = read_until(port, how.sync_wait_ms, [](const auto& g) { return ends_with_reply(g); });
    got.insert(got.begin(), begun.begin(), begun.end());
    if (sync_reply_form(got) != SyncReply::kNone) return;
    begun = reply_begun(got);
    if (!got.empty()) heard = got;
  }
  const std::string tries = std::to_string(how.sync_tries) + " syncs";
  if (heard.empty())
    throw FirmwareError(FirmwareFailure::kNoPower,
                        port.description() + ": the boot loader did not answer " + tries +
                            ": is the Falcon's power supply plugged in? (USB power alone does not run it)");
  const auto shown = std::span(heard).first(std::min<std::size_t>(heard.size(), 16));
  throw FirmwareError(FirmwareFailure::kNoBootLoader, port.description() + ": no boot loader answered " +
                                                          tries + " (the last answer was '" + hex(shown) +
                                                          "', not 0a 44 2c 0d with or without a leading 00)");
}

/// The start: 'A' at the upload rate, echoed (alone, or after one byte: libnifalcon's libftdi notes 13 41).
void start_upload(SerialPort& port) {
  port.set_dtr(false);
  port.set_baud_divisor(boot::kUploadBaudDivisor);
  port.write(std::span(&boot::kStartUpload, 1), 100);
  const auto ack =
      read_until(port, 1000, [](const auto& g) { return !g.empty() && g.back() == boot::kStartUpload; });
  if (ack.empty() || ack.size() > 2 || ack.back() != boot::kStartUpload)
    throw FirmwareError(FirmwareFailure::kNoBootLoader,
                        port.description() + ": the boot loader did not accept the upload (answered '" +
                            hex(ack) + "' to 41)");
}

void send_image(SerialPort& port, std::span<const std::uint8_t> image) {
  for (std::size_t at = 0; at < image.size(); at += boot::kBlockBytes) {
    const auto block = image.subspan(at, std::min(boot::kBlockBytes, image.size() - at));
    port.write(block, 1000);
    const auto echo = read_bytes(port, block.size(), 1000);
    if (!std::equal(echo.begin(), echo.end(), block.begin(), block.end()))
      throw FirmwareError(FirmwareFailure::kEchoMismatch,
                          port.description() + ": firmware upload: the echo of block " +
                              std::to_string(at / boot::kBlockBytes) + " (bytes " + std::to_string(at) + "–" +
                              std::to_string(at + block.size() - 1) + " of " + std::to_string(image.size()) +
                              ") differs: " + std::to_string(echo.size()) + " of " +
                              std::to_string(block.size()) + " bytes came back" +
                              (echo.size() == block.size() ? ", not the same" : "") +
                              " (a flaky line or USB hub, not the file)",
                          at / boot::kBlockBytes);
  }
}
}  // namespace

const char* to_string(FirmwareFailure f) {
  switch (f) {
    case FirmwareFailure::kNoPower:
      return "no power (boot loader silent)";
    case FirmwareFailure::kNoBootLoader:
      return "no boot loader";
    case FirmwareFailure::kEchoMismatch:
      return "echo mismatch";
    case FirmwareFailure::kFileWrong:
      return "file wrong";
  }
  return "?";
}

SyncReply sync_reply_form(std::span<const std::uint8_t> got) {
  constexpr std::size_t n = sizeof boot::kSyncReply;
  const auto reply_at = [&](std::size_t at) {
    return got.size() - at >= n &&
           std::equal(got.begin() + at, got.begin() + at + n, std::begin(boot::kSyncReply));
  };
  // A late answer to the previous sync may come before this one's: a run of replies, each in either form.
  SyncReply form = SyncReply::kNone;
  for (std::size_t at = 0; at < got.size();) {
    if (reply_at(at)) {
      form = SyncReply::kPlain;
      at += n;
    } else if (got[at] == 0x00 && reply_at(at + 1)) {
      form = SyncReply::kLeadingZero;
      at += n + 1;
    } else {
      return SyncReply::kNone;
    }
  }
  return form;
}

std::vector<std::uint8_t> read_firmware_file(const std::string& path) {
  const std::string where = "firmware_file " + path;
  const auto wrong = [](const std::string& what) { return FirmwareError(FirmwareFailure::kFileWrong, what); };
  if (path.empty())
    throw wrong(
        "firmware_file: not set, and the Falcon has no firmware running: name the firmware "
        "image that came with the Falcon's drivers (docs/DEVICES.md)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw wrong(where + ": cannot be read (missing, or no permission)");
  std::vector<std::uint8_t> image{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (image.empty()) throw wrong(where + ": is empty");
  if (image.size() < sizeof boot::kImageMagic ||
      !std::equal(std::begin(boot::kImageMagic), std::end(boot::kImageMagic), image.begin()))
    throw wrong(where + ": not a Falcon firmware image (it begins " +
                hex(std::span(image).first(std::min<std::size_t>(image.size(), 4))) + ", not aa 08)");
  if (image.size() < boot::kMinImageBytes)
    throw wrong(where + ": truncated (" + std::to_string(image.size()) +
                " bytes; a Falcon image has at least " + std::to_string(boot::kMinImageBytes) + ")");
  if (image.size() > boot::kMaxImageBytes)
    throw wrong(where + ": too large for a Falcon image (" + std::to_string(image.size()) + " bytes)");
  return image;
}

void enter_firmware_mode(SerialPort& port) {
  port.set_latency_ms(boot::kFirmwareLatencyMs);
  port.set_baud_divisor(boot::kFirmwareBaudDivisor);
  port.purge();
}

bool firmware_answers(SerialPort& port) {
  // Homing mode on, as in every packet: a Falcon already homed stays homed (docs/DEVICES.md, "Homing").
  const Packet quiet = encode(Command{{}, 0, true});
  PacketStream<Status> stream(&decode_status);
  for (int i = 0; i < 10; ++i) {
    port.write(quiet, 100);
    const auto got = read_bytes(port, kPacketSize, 20);
    bool answered = false;
    stream.feed(got, [&](const Status&) { answered = true; });
    if (answered) return true;
  }
  return false;
}

void upload_firmware(SerialPort& port, std::span<const std::uint8_t> image, const FirmwareLoading& how) {
  boot_loader_sync(port, how);
  start_upload(port);
  send_image(port, image);
  enter_firmware_mode(port);
  if (!firmware_answers(port))
    throw FirmwareError(FirmwareFailure::kFileWrong,
                        port.description() + ": the firmware did not answer after the upload (" +
                            std::to_string(image.size()) +
                            " bytes, every block echoed): the file is not the Falcon's firmware, or is "
                            "incomplete");
}

namespace {
std::string failure_history(const std::array<int, 4>& failed) {
  std::string history;
  for (std::size_t f = 0; f < failed.size(); ++f)
    if (failed[f] > 0)
      history += (history.empty() ? "" : ", ") + std::to_string(failed[f]) + " " +
                 to_string(static_cast<FirmwareFailure>(f));
  return history;
}
}  // namespace

int load_firmware(SerialPort& port, std::span<const std::uint8_t> image, const FirmwareLoading& how) {
  std::array<int, 4> failed{};  // by FirmwareFailure
  for (int attempt = 1;; ++attempt) {
    try {
      upload_firmware(port, image, how);
      if (attempt > 1) spdlog::info("{}: firmware loaded on attempt {}", port.description(), attempt);
      return attempt;
    } catch (const FirmwareError& e) {
      ++failed[static_cast<std::size_t>(e.failure)];
      // Not one byte from the boot loader, and never a byte before: the microcontroller is not running (no
      // power supply), which no reopen changes, so one attempt (100 syncs, 2.5 s) and not ten. A loader
      // that has answered, even wrongly, or one that falls silent after a failed upload, gets every attempt.
      const bool never_heard = attempt == 1 && e.failure == FirmwareFailure::kNoPower;
      if (never_heard && attempt < how.attempts)
        throw FirmwareError(e.failure,
                            std::string(e.what()) + " [gave up after the first of " +
                                std::to_string(how.attempts) +
                                " attempts: the boot loader sent not one byte; plug in the power supply and "
                                "run again]");
      if (attempt >= how.attempts)
        throw FirmwareError(e.failure,
                            std::string(e.what()) + " [firmware load failed " + std::to_string(attempt) +
                                " time(s): " + failure_history(failed) + "]",
                            e.block);
      spdlog::warn("{} [attempt {} of {}; closing and reopening the device]", e.what(), attempt,
                   how.attempts);
    }
    port.reopen();
  }
}

}  // namespace forcelink::master::falcon
