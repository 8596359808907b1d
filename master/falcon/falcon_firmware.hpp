#pragma once
// Bringing a Falcon up (docs/DEVICES.md, "Firmware"): its microcontroller boots into a loader that takes
// the firmware over the serial line each time the Falcon is powered. forcelink does not ship Novint's
// firmware; the user names the file (`firmware_file:`). A Falcon whose firmware already answers is not
// reloaded.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "master/falcon/ftdi_link.hpp"

namespace forcelink::master::falcon {

/// The image in `path`, checked: throws DeviceError naming the file for a missing, unreadable, empty,
/// truncated (shorter than any Falcon firmware) or wrong (not a Falcon image) file.
std::vector<std::uint8_t> read_firmware_file(const std::string& path);

/// The serial line as the firmware speaks it (1 ms latency timer, its baud rate), buffers purged.
void enter_firmware_mode(FtdiLink& link);
/// True when the firmware answers a command packet within a few tries.
bool firmware_answers(FtdiLink& link);
/// The boot loader's handshake and baud switch, then the image in blocks each echoed back and compared,
/// then the firmware's mode and the check that it answers. Throws DeviceError saying which step failed.
void upload_firmware(FtdiLink& link, std::span<const std::uint8_t> image);

// The facts of the boot loader's protocol (libnifalcon documents them), shared with the simulated Falcon.
namespace boot {
inline constexpr std::uint16_t kBootBaudDivisor = 0x4138;   ///< 9600 baud
inline constexpr std::uint16_t kUploadBaudDivisor = 0x15;   ///< about 140 kbaud
inline constexpr std::uint16_t kFirmwareBaudDivisor = 0x2;  ///< the firmware's rate
inline constexpr int kBootLatencyMs = 16, kFirmwareLatencyMs = 1;
inline constexpr std::uint8_t kSync[] = {0x0a, 0x43, 0x0d};             ///< "\nC\r"
inline constexpr std::uint8_t kSyncReply[] = {0x0a, 0x44, 0x2c, 0x0d};  ///< "\nD,\r"
inline constexpr std::uint8_t kStartUpload = 0x41;                      ///< 'A', echoed
inline constexpr std::size_t kBlockBytes = 62;               ///< one full-speed packet less the status
inline constexpr std::uint8_t kImageMagic[] = {0xaa, 0x08};  ///< how every known Falcon image begins
inline constexpr std::size_t kMinImageBytes = 4096, kMaxImageBytes = 65536;
}  // namespace boot

}  // namespace forcelink::master::falcon
