// The slave's TDPA count over TCP (protocol 1.7, EnvFeedback flag bit 6; docs/PROTOCOL.md): forcelink-master
// in lockstep with a 200 ms round trip and TDPA against a forcelink-slave with TDPA. Issue 38 left the
// summary's "TDPA damped N ticks" counting the slave's share only in process; now the master's line names the
// slave's count as the slave's own log line does, tick for tick (lockstep: the last feedback is the slave's
// last tick). About 2 s.
#include <gtest/gtest.h>

#include <regex>

#include "common/app/child_process.hpp"
#include "common/net/frame_socket.hpp"
#include "support/process_helpers.hpp"

namespace forcelink {
namespace {

using namespace std::chrono_literals;

/// The first number the log's text names after `pattern`'s group, or -1.
long long first_count(const std::string& log, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(log, m, std::regex(pattern))) return -1;
  return std::stoll(m[1].str());
}

TEST(TdpaCountOverTcp, TheMastersSummaryNamesTheSlavesDampedTicksAsTheSlaveLogsThem) {
  const std::uint16_t port = free_port();
  const std::string address = "127.0.0.1:" + std::to_string(port);
  ChildProcess slave({testing::binary("slave/forcelink-slave"), "--config",
                      testing::temp_text("tdpa_count_slave.yaml", "passivity: tdpa\n"), "--listen", address,
                      "--log-level", "info"},
                     testing::temp_file("tdpa_count_slave_" + std::to_string(port) + ".log"));
  ASSERT_TRUE(wait_for_port(port, 5s)) << slave.log();
  const std::string master_yaml =
      "mapping: {kind: velocity_force}\npassivity: tdpa\ndelay: {forward_ticks: 100, backward_ticks: 100}\n";
  ChildProcess master({testing::binary("master/forcelink-master"), "--config",
                       testing::temp_text("tdpa_count_master.yaml", master_yaml), "--slave", address, "--lockstep",
                       "--duration", "20", "--log-level", "warn"},
                      testing::temp_file("tdpa_count_master_" + std::to_string(port) + ".log"));
  ASSERT_EQ(master.wait(60s), 0) << master.log();
  ASSERT_TRUE(testing::wait_for_log(slave, "TDPA damped", 5s)) << slave.log();
  const std::string line = master.log();
  std::printf("%s\n", line.c_str());
  const long long at_slave = first_count(line, R"(master, (\d+) at the slave\))");
  const long long at_master = first_count(line, R"(ticks: (\d+) at the master)");
  const long long total = first_count(line, R"(TDPA damped (\d+) ticks:)");
  const long long slave_says = first_count(slave.log(), R"(TDPA damped (\d+) ticks here)");
  ASSERT_GT(at_slave, 0) << line;
  EXPECT_EQ(at_slave, slave_says) << slave.log();
  EXPECT_EQ(total, at_master + at_slave) << line;
  slave.signal(SIGTERM);
}

}  // namespace
}  // namespace forcelink
