// Loading the Falcon's firmware against scripted boot loaders behind the SerialPort interface: each way a
// load fails on real units (libnifalcon's issues #24, #67) made to happen, and each told apart. The upload
// through USB to the simulated Falcon is in usb_test.cpp.
#include <gtest/gtest.h>

#include <deque>
#include <optional>
#include <utility>
#include <vector>

#include "master/devices/falcon/falcon_firmware.hpp"
#include "master/devices/falcon/falcon_packet.hpp"

using namespace forcelink::master::falcon;

namespace {
std::vector<std::uint8_t> image(std::size_t n = 4096) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(i * 7 + 3);
  v[0] = boot::kImageMagic[0];
  v[1] = boot::kImageMagic[1];
  return v;
}

/// A boot loader and firmware as scripted: how it answers the sync, from which sync on, whether it echoes
/// a block wrong on its first attempts, and whether the image it got runs.
class ScriptedFalcon final : public SerialPort {
 public:
  enum class Sync { kSilent, kPlain, kLeadingZero, kGarbage } sync = Sync::kPlain;
  int answers_from_sync = 1;  ///< the first sync (counted per attempt) it answers
  int bad_echo_attempts = 0;  ///< on attempts up to this one, block `bad_block` echoes wrong
  int silent_from_attempt = 0;  ///< from this attempt on (0: never) it answers no sync, as a hung loader
  /// >0: it answers one sync only (then waits for the 'A', as the TMS320's loader does), and that reply
  /// straddles the host's wait: this many bytes now, the rest after the host's next write (the chip's
  /// latency timer fired mid-reply, and the host's wait ended before the next one).
  std::size_t split_reply_after = 0;
  std::size_t bad_block = 3;
  bool runs_image = true;  ///< the uploaded image starts as firmware
  int attempt = 1, reopens = 0, syncs = 0;

  void purge() override { to_host_.clear(); }
  void set_latency_ms(int) override {}
  void set_baud_divisor(std::uint16_t d) override {
    if (divisor_ == boot::kUploadBaudDivisor && d == boot::kFirmwareBaudDivisor)
      running_ = runs_image && received_ == image();
    divisor_ = d;
  }
  void set_line_8n1() override {}
  void set_dtr(bool) override {}
  void set_rts(bool) override {}
  void write(std::span<const std::uint8_t> bytes, int) override {
    queue(std::exchange(held_, {}));
    if (running_ && divisor_ == boot::kFirmwareBaudDivisor) return queue(encode(Status{}));
    if (divisor_ == boot::kBootBaudDivisor) return on_sync();
    if (divisor_ != boot::kUploadBaudDivisor) return;
    if (!started_ && bytes.size() == 1 && bytes[0] == boot::kStartUpload) {
      started_ = true;
      return queue(bytes);
    }
    std::vector<std::uint8_t> echo(bytes.begin(), bytes.end());
    if (attempt <= bad_echo_attempts && received_.size() == bad_block * boot::kBlockBytes) echo[5] ^= 0x40;
    received_.insert(received_.end(), bytes.begin(), bytes.end());
    queue(echo);
  }
  std::size_t read(std::span<std::uint8_t> out, int) override {
    std::size_t n = 0;
    for (; n < out.size() && !to_host_.empty(); ++n) {
      out[n] = to_host_.front();
      to_host_.pop_front();
    }
    return n;
  }
  void reopen() override {
    ++reopens;
    ++attempt;
    syncs = 0;
    started_ = running_ = false;
    received_.clear();
    to_host_.clear();
  }
  [[nodiscard]] const std::string& description() const override { return name_; }

 private:
  void queue(std::span<const std::uint8_t> b) { to_host_.insert(to_host_.end(), b.begin(), b.end()); }
  void on_sync() {
    if (++syncs < answers_from_sync) return;
    if (split_reply_after > 0) {
      if (syncs > answers_from_sync) return;
      const std::span<const std::uint8_t> reply(boot::kSyncReply);
      queue(reply.first(split_reply_after));
      held_.assign(reply.begin() + static_cast<std::ptrdiff_t>(split_reply_after), reply.end());
      return;
    }
    if (silent_from_attempt > 0 && attempt >= silent_from_attempt) return;
    const std::uint8_t garbage[] = {0x13, 0x13, 0x7f};
    switch (sync) {
      case Sync::kSilent:
        return;
      case Sync::kLeadingZero:
        to_host_.push_back(0x00);
        [[fallthrough]];
      case Sync::kPlain:
        return queue(boot::kSyncReply);
      case Sync::kGarbage:
        return queue(garbage);
    }
  }
  std::string name_ = "scripted Falcon";
  std::uint16_t divisor_ = 0;
  bool started_ = false, running_ = false;
  std::vector<std::uint8_t> received_;
  std::deque<std::uint8_t> to_host_;
  std::vector<std::uint8_t> held_;  // what the chip sends only after the host's next write
};

/// Quick syncs for the tests: the scripted loader answers at once.
FirmwareLoading quick(int attempts = 1, int sync_tries = 100) {
  return {attempts, sync_tries, /*sync_wait_ms=*/1};
}

std::optional<FirmwareError> error_of(ScriptedFalcon& f, const FirmwareLoading& how) {
  try {
    load_firmware(f, image(), how);
  } catch (const FirmwareError& e) {
    return e;
  }
  return std::nullopt;
}
}  // namespace

TEST(FalconFirmware, TheSyncReplyIsRecognisedInBothFormsAndNothingElse) {
  const std::vector<std::uint8_t> plain{0x0a, 0x44, 0x2c, 0x0d}, zero{0x00, 0x0a, 0x44, 0x2c, 0x0d};
  EXPECT_EQ(sync_reply_form(plain), SyncReply::kPlain);
  EXPECT_EQ(sync_reply_form(zero), SyncReply::kLeadingZero);
  // A late answer to the previous sync before this one's: still replies only.
  std::vector<std::uint8_t> late = plain;
  late.insert(late.end(), zero.begin(), zero.end());
  EXPECT_EQ(sync_reply_form(late), SyncReply::kLeadingZero);
  EXPECT_EQ(sync_reply_form(std::vector<std::uint8_t>{0x00, 0x00, 0x0a, 0x44, 0x2c, 0x0d}), SyncReply::kNone);
  EXPECT_EQ(sync_reply_form(std::vector<std::uint8_t>{0x13, 0x0a, 0x44, 0x2c, 0x0d}), SyncReply::kNone);
  EXPECT_EQ(sync_reply_form(std::vector<std::uint8_t>{0x0a, 0x44, 0x2c}), SyncReply::kNone);
  EXPECT_EQ(sync_reply_form(std::vector<std::uint8_t>{}), SyncReply::kNone);
}

TEST(FalconFirmware, LoadsWhetherTheBootLoaderAnswersWithOrWithoutALeadingZero) {
  for (const auto form : {ScriptedFalcon::Sync::kPlain, ScriptedFalcon::Sync::kLeadingZero}) {
    ScriptedFalcon f;
    f.sync = form;
    EXPECT_EQ(load_firmware(f, image(), quick()), 1);
    EXPECT_TRUE(firmware_answers(f));
  }
}

TEST(FalconFirmware, WaitsForTheBootLoaderAsPatientlyAsLibnifalcon) {
  // It answers only from its 60th sync: within libnifalcon's 100 tries, beyond the 20 this driver once sent.
  ScriptedFalcon f;
  f.answers_from_sync = 60;
  EXPECT_EQ(load_firmware(f, image(), quick(1, 100)), 1);
  EXPECT_EQ(FirmwareLoading{}.sync_tries, 100);
  ScriptedFalcon impatient;
  impatient.answers_from_sync = 60;
  const auto e = error_of(impatient, quick(1, 20));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure, FirmwareFailure::kNoPower);
}

TEST(FalconFirmware, ASyncReplyThatStraddlesTheWaitIsTakenWhenItsRestArrives) {
  // Seen beside two busy loops: the one reply came as 0a 44 2c, then 0d in the next wait, and a driver
  // that judged each wait alone heard "0d" and gave up 100 syncs later (the loader answers only once).
  for (const std::size_t head : {1u, 2u, 3u}) {
    ScriptedFalcon f;
    f.split_reply_after = head;
    EXPECT_EQ(load_firmware(f, image(), quick()), 1) << "the reply split after " << head << " bytes";
    EXPECT_EQ(f.syncs, 2) << "answered by the second wait, not by giving up";
  }
}

TEST(FalconFirmware, ASilentBootLoaderIsNoPower) {
  ScriptedFalcon f;
  f.sync = ScriptedFalcon::Sync::kSilent;
  const auto e = error_of(f, quick(1, 5));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure, FirmwareFailure::kNoPower);
  EXPECT_NE(std::string(e->what()).find("did not answer 5 syncs: is the Falcon's power supply plugged in?"),
            std::string::npos)
      << e->what();
}

TEST(FalconFirmware, ABootLoaderSilentOnTheFirstAttemptEndsTheLoadWithoutRetrying) {
  // No power supply: 100 syncs (2.5 s on the device) and the load ends, not 10 attempts of them (25 s).
  ScriptedFalcon f;
  f.sync = ScriptedFalcon::Sync::kSilent;
  const auto e = error_of(f, quick(10));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure, FirmwareFailure::kNoPower);
  EXPECT_EQ(f.reopens, 0);
  EXPECT_EQ(f.syncs, 100);
  EXPECT_NE(std::string(e->what()).find("is the Falcon's power supply plugged in?"), std::string::npos);
  EXPECT_NE(std::string(e->what()).find("[gave up after the first of 10 attempts: the boot loader sent not one"),
            std::string::npos)
      << e->what();
}

TEST(FalconFirmware, ALoaderThatAnswersWronglyOrFallsSilentLaterKeepsEveryAttempt) {
  ScriptedFalcon garbage;  // bytes, but never the sync reply: libnifalcon's patience, all attempts
  garbage.sync = ScriptedFalcon::Sync::kGarbage;
  const auto wrong = error_of(garbage, quick(4, 5));
  ASSERT_TRUE(wrong);
  EXPECT_EQ(garbage.reopens, 3);
  EXPECT_NE(std::string(wrong->what()).find("[firmware load failed 4 time(s): 4 no boot loader]"),
            std::string::npos)
      << wrong->what();
  // A first upload that fails, then a loader silent on the next attempts (hung): it has answered before,
  // so silence is not taken for no power, and every attempt is made.
  ScriptedFalcon hung;
  hung.bad_echo_attempts = 1;
  hung.silent_from_attempt = 2;
  const auto later = error_of(hung, quick(4, 5));
  ASSERT_TRUE(later);
  EXPECT_EQ(hung.reopens, 3);
  EXPECT_NE(std::string(later->what()).find("[firmware load failed 4 time(s): 3 no power (boot loader silent), "
                                            "1 echo mismatch]"),
            std::string::npos)
      << later->what();
}

TEST(FalconFirmware, AnAnswerThatIsNoSyncReplyIsNoBootLoaderAndShowsWhatCame) {
  ScriptedFalcon f;
  f.sync = ScriptedFalcon::Sync::kGarbage;
  const auto e = error_of(f, quick(1, 5));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure, FirmwareFailure::kNoBootLoader);
  EXPECT_NE(std::string(e->what()).find("no boot loader answered 5 syncs (the last answer was '13 13 7f'"),
            std::string::npos)
      << e->what();
}

TEST(FalconFirmware, AnEchoThatDiffersNamesItsBlockAndDoesNotBlameTheFile) {
  ScriptedFalcon f;
  f.bad_echo_attempts = 1;
  f.bad_block = 3;
  const auto e = error_of(f, quick());
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure, FirmwareFailure::kEchoMismatch);
  EXPECT_EQ(e->block, 3u);
  // Block 3 holds bytes 3·62 = 186 to 247.
  EXPECT_NE(std::string(e->what()).find("the echo of block 3 (bytes 186–247 of 4096) differs"),
            std::string::npos)
      << e->what();
  EXPECT_NE(std::string(e->what()).find("not the file"), std::string::npos);
}

TEST(FalconFirmware, AnImageTheFalconDoesNotRunIsTheFileWrong) {
  ScriptedFalcon f;
  f.runs_image = false;
  const auto e = error_of(f, quick());
  ASSERT_TRUE(e);
  EXPECT_EQ(e->failure, FirmwareFailure::kFileWrong);
  EXPECT_NE(std::string(e->what()).find("every block echoed"), std::string::npos) << e->what();
}

TEST(FalconFirmware, ALoadThatFailsOnceSucceedsOnTheSecondAttemptAfterAReopen) {
  ScriptedFalcon f;
  f.bad_echo_attempts = 1;
  EXPECT_EQ(load_firmware(f, image(), quick(10)), 2);
  EXPECT_EQ(f.reopens, 1);
  EXPECT_TRUE(firmware_answers(f));
}

TEST(FalconFirmware, AfterTheLastAttemptTheMessageCountsEachFailure) {
  ScriptedFalcon f;
  f.bad_echo_attempts = 10;
  const auto e = error_of(f, quick(3));
  ASSERT_TRUE(e);
  EXPECT_EQ(f.reopens, 2);  // between the three attempts, not after the last
  EXPECT_EQ(e->failure, FirmwareFailure::kEchoMismatch);
  EXPECT_NE(std::string(e->what()).find("[firmware load failed 3 time(s): 3 echo mismatch]"),
            std::string::npos)
      << e->what();
  EXPECT_EQ(FirmwareLoading{}.attempts, 10);  // libnifalcon's
}

TEST(FalconFirmware, AWrongFileIsItsOwnFailureBeforeTheDeviceIsTouched) {
  try {
    read_firmware_file("");
    FAIL() << "an empty path was accepted";
  } catch (const FirmwareError& e) {
    EXPECT_EQ(e.failure, FirmwareFailure::kFileWrong);
  }
}
