// forcelink-falcon, the bench tool (master/devices/falcon/main.cpp), run as a process against a simulated
// Falcon in this program's test bed: what a lab runs first on a new unit.
#include "falcon/usb_fixture.hpp"
#include "support/process_helpers.hpp"
#include "tests/support/umockdev.hpp"

namespace {
class FalconTool : public FalconUsb {
 protected:
  int run(std::vector<std::string> args) {
    args.insert(args.begin(), forcelink::testing::binary("master/forcelink-falcon"));
    return forcelink::testing::run_under_testbed(args, bed.root(), "forcelink-falcon test");
  }
};
}  // namespace

TEST_F(FalconTool, ListsLoadsTheFirmwareCyclesTheLedsAndRendersASpring) {
  const auto i = plug(/*firmware_running=*/false);
  const std::string firmware = settings().firmware_file;
  EXPECT_EQ(run({"list"}), 0);
  EXPECT_EQ(run({"leds"}), 3) << "no firmware runs yet: it must say so (3: the device cannot be used)";
  EXPECT_EQ(run({"firmware", "--firmware", firmware}), 0);
  EXPECT_TRUE(sim(i, [](SimulatedFalcon& f) { return f.firmware_running(); }));
  EXPECT_EQ(run({"firmware", "--firmware", firmware}), 0);  // already running: not loaded again
  EXPECT_EQ(sim(i, [](SimulatedFalcon& f) { return f.uploads(); }), 1u);
  EXPECT_EQ(run({"leds"}), 0);
  EXPECT_EQ(sim(i, [](SimulatedFalcon& f) { return f.last_command().leds; }), 0);  // off at the end
  // The simulated hand homes it (2 s of packets, then held still): the spring acts for the rest.
  // The simulated bus on a loaded host answers late: the fixture's patience (FalconUsb::settings()).
  EXPECT_EQ(run({"spring", "--seconds", "4", "--max-force", "1", "--reply-timeout-ms", "50",
                 "--lost-after-ms", "2000"}),
            0);
  EXPECT_TRUE(sim(i, [](SimulatedFalcon& f) { return f.homed(); }));
  EXPECT_LE(sim(i, [](SimulatedFalcon& f) { return f.max_joint_torque_seen(); }), 0.1);  // 1 N, gently
  EXPECT_EQ(sim(i, [](SimulatedFalcon& f) { return f.last_command().motor; }),
            (std::array<std::int16_t, 3>{0, 0, 0}));  // zero torque on exit
}
