#pragma once
// Bringing a Falcon up (docs/DEVICES.md, "Firmware"): its microcontroller boots into a loader that takes
// the firmware over the serial line each time the Falcon is powered. forcelink does not ship Novint's
// firmware; the user names the file (`firmware_file:`). A Falcon whose firmware already answers is not
// reloaded.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "master/devices/falcon/serial_port.hpp"

namespace forcelink::master::falcon {

/// Why a firmware load failed, each with its own message (docs/DEVICES.md, "Firmware").
enum class FirmwareFailure {
  kNoPower,       ///< the boot loader sent not one byte: no power supply (USB power alone does not run it)
  kNoBootLoader,  ///< something answered, but not the boot loader's sync (or it refused the start)
  kEchoMismatch,  ///< the boot loader echoed a block differently (or not at all): the line, not the file
  kFileWrong,     ///< the file is not a Falcon image (size, content), or the Falcon does not run it
};
const char* to_string(FirmwareFailure f);

struct FirmwareError : DeviceError {
  FirmwareError(FirmwareFailure f, const std::string& what, std::size_t block_index = 0)
      : DeviceError(what), failure(f), block(block_index) {}
  FirmwareFailure failure;
  std::size_t block;  ///< kEchoMismatch: the block (from 0) whose echo differed
};

/// How patient a load is (libnifalcon's: 100 sync tries, 10 uploads; FalconCommLibUSB.cpp,
/// FalconCLIBase.cpp).
struct FirmwareLoading {
  int attempts = 10;     ///< whole uploads, the device closed and reopened between them
  int sync_tries = 100;  ///< boot loader syncs an upload sends before it gives up
  int sync_wait_ms =
      25;  ///< [ms] each sync's wait for the reply (the loader's 16 ms latency timer, and some)
};

/// The image in `path`, checked: throws FirmwareError (kFileWrong) naming the file for a missing,
/// unreadable, empty, truncated (shorter than any Falcon firmware) or wrong (not a Falcon image) file.
std::vector<std::uint8_t> read_firmware_file(const std::string& path);

/// The serial line as the firmware speaks it (1 ms latency timer, its baud rate), buffers purged.
void enter_firmware_mode(SerialPort& port);
/// True when the firmware answers a command packet within a few tries.
bool firmware_answers(SerialPort& port);

/// The forms of the boot loader's sync reply: "\nD,\r", or the same after a 00 (libnifalcon accepts
/// both: FalconCommLibUSB.cpp, its "Apple" and "Linux" cases).
enum class SyncReply { kNone, kPlain, kLeadingZero };
/// Which form `got` is: nothing but replies (a late answer to an earlier sync may precede), the last one's;
/// kNone when anything else is in it.
SyncReply sync_reply_form(std::span<const std::uint8_t> got);

/// One upload: the boot loader's handshake and baud switch, then the image in blocks each echoed back and
/// compared, then the firmware's mode and the check that it answers. Throws FirmwareError.
void upload_firmware(SerialPort& port, std::span<const std::uint8_t> image, const FirmwareLoading& how = {});
/// Up to how.attempts uploads, the device closed and reopened after each failed one (loading is flaky on
/// real units: libnifalcon's issues #24, #67); each failure logged. Returns the attempt that worked (from
/// 1); throws the last FirmwareError, its message saying how many attempts failed and how. A first attempt
/// that hears not one byte from the boot loader (no power supply) ends the load at once: a reopen does not
/// power a Falcon.
int load_firmware(SerialPort& port, std::span<const std::uint8_t> image, const FirmwareLoading& how = {});

// The facts of the boot loader's protocol (libnifalcon documents them), shared with the simulated Falcon.
namespace boot {
inline constexpr std::uint16_t kBootBaudDivisor = 0x4138;   ///< 9600 baud
inline constexpr std::uint16_t kUploadBaudDivisor = 0x15;   ///< about 140 kbaud
inline constexpr std::uint16_t kFirmwareBaudDivisor = 0x2;  ///< the firmware's rate
inline constexpr int kBootLatencyMs = 16, kFirmwareLatencyMs = 1;
inline constexpr std::uint8_t kSync[] = {0x0a, 0x43, 0x0d};             ///< "\nC\r"
inline constexpr std::uint8_t kSyncReply[] = {0x0a, 0x44, 0x2c, 0x0d};  ///< "\nD,\r", or after a 00
inline constexpr std::uint8_t kStartUpload = 0x41;                      ///< 'A', echoed
inline constexpr std::size_t kBlockBytes = 62;               ///< one full-speed packet less the status
inline constexpr std::uint8_t kImageMagic[] = {0xaa, 0x08};  ///< how every known Falcon image begins
inline constexpr std::size_t kMinImageBytes = 4096, kMaxImageBytes = 65536;
}  // namespace boot

}  // namespace forcelink::master::falcon
