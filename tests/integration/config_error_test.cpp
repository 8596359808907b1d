// Config and usage errors of the real programs (issue 35, item 9): every one exits 2 and names the config's
// file, line and key — a file a key names (missing, a directory, a link loop, /dev/zero), a host that does
// not resolve — and a file's problem is found before any connection (nothing listens at the slave's port:
// a master that got as far as connecting would say "refused"). Each case is a process that exits at once;
// the whole test takes about 2 s.
#include <gtest/gtest.h>

#include <filesystem>
#include <tuple>

#include "common/app/child_process.hpp"
#include "support/process_helpers.hpp"

namespace forcelink {
namespace {

using namespace std::chrono_literals;
using testing::binary;
using testing::temp_file;

struct Outcome {
  int status;
  std::string log;
};

Outcome run(const std::vector<std::string>& argv) {
  ChildProcess p(argv, temp_file("config_error.log"));
  const int status = p.wait(15s);
  return {status, p.log()};
}

TEST(ConfigErrors, ABadFileAKeyNamesExitsWith2NamingTheConfigsLineAndKeyBeforeAnyConnection) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("forcelink_cfgerr_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "folder");
  std::filesystem::create_symlink(dir / "loop_b", dir / "loop_a");
  std::filesystem::create_symlink(dir / "loop_a", dir / "loop_b");
  const std::string slave = "127.0.0.1:" + std::to_string(free_port());  // nothing listens there
  const std::vector<std::pair<std::string, std::string>> targets = {
      {(dir / "missing.yaml").string(), "which does not exist"},
      {(dir / "folder").string(), "a directory, not a file"},
      {(dir / "loop_a").string(), "which cannot be opened"},
      {"/dev/zero", "which is not a regular file"}};
  for (const auto& [target, why] : targets) {
    // task_file on line 2; the operator's file on line 4, inside device:.
    const std::string task =
        testing::temp_text("bad_task.yaml", "rate_hz: 1000\ntask_file: " + target + "\n");
    const std::string op = testing::temp_text(
        "bad_operator.yaml",
        "rate_hz: 1000\ndevice:\n  kind: scripted_operator\n  operator_file: " + target + "\n");
    for (const auto& [cfg, where] : {std::pair{task, ":2: key 'task_file': names "},
                                     std::pair{op, ":4: key 'device.operator_file': names "}}) {
      for (const char* mode : {"--lockstep", "--log-level=info"}) {
        const Outcome r = run({binary("master/forcelink-master"), "--config", cfg, "--slave", slave, mode});
        EXPECT_EQ(r.status, 2) << r.log;
        EXPECT_NE(r.log.find(cfg + where + target + ", " + why), std::string::npos) << r.log;
        EXPECT_EQ(r.log.find("refused"), std::string::npos) << r.log;
      }
    }
  }
  // A file that is there but does not load as what the key says: both places are named, still before any
  // connection (issue 35: a bad operator_file was found after the master had taken control).
  const std::string bad_op = testing::temp_text("bad_operator_params.yaml", "name: x\nno_such_key: 1\n");
  const std::string bad_task = testing::temp_text("bad_task_params.yaml", "rounds: -3\n");
  const std::string op_cfg = testing::temp_text(
      "names_bad_operator.yaml", "device:\n  kind: scripted_operator\n  operator_file: " + bad_op + "\n");
  const std::string task_cfg = testing::temp_text("names_bad_task.yaml", "task_file: " + bad_task + "\n");
  for (const auto& [cfg, where, inner] :
       {std::tuple{op_cfg,
                   std::string(":3: key 'device.operator_file': the operator it names does not load: "),
                   bad_op + ":2: key 'no_such_key'"},
        std::tuple{task_cfg, std::string(":1: key 'task_file': the task it names does not load: "),
                   bad_task + ":1: key 'rounds'"}}) {
    const Outcome r = run({binary("master/forcelink-master"), "--config", cfg, "--slave", slave, "--lockstep"});
    EXPECT_EQ(r.status, 2) << r.log;
    EXPECT_NE(r.log.find(cfg + where + inner), std::string::npos) << r.log;
    EXPECT_EQ(r.log.find("refused"), std::string::npos) << r.log;
  }
  std::filesystem::remove_all(dir);
}

TEST(ConfigErrors, AHostThatDoesNotResolveNamesTheConfigsLineAndKey) {
  const std::string master_cfg =
      testing::temp_text("unresolvable_master.yaml", "rate_hz: 1000\nslave: no-such-host.invalid:7700\n");
  Outcome r = run({binary("master/forcelink-master"), "--config", master_cfg});
  EXPECT_EQ(r.status, 2) << r.log;
  EXPECT_NE(r.log.find(master_cfg + ":2: key 'slave': cannot resolve host 'no-such-host.invalid'"),
            std::string::npos)
      << r.log;
  const std::string slave_cfg =
      testing::temp_text("unresolvable_slave.yaml", "rate_hz: 1000\n\nlisten: no-such-host.invalid:7700\n");
  r = run({binary("slave/forcelink-slave"), "--config", slave_cfg});
  EXPECT_EQ(r.status, 2) << r.log;
  EXPECT_NE(r.log.find(slave_cfg + ":3: key 'listen': cannot resolve host"), std::string::npos) << r.log;
  // From the flag, the flag is named.
  r = run({binary("master/forcelink-master"), "--slave", "no-such-host.invalid:7700"});
  EXPECT_EQ(r.status, 2) << r.log;
  EXPECT_NE(r.log.find("--slave: cannot resolve host"), std::string::npos) << r.log;
}

TEST(ConfigErrors, EveryUsageErrorExitsWith2AndHelpAndVersionWith0) {
  const std::vector<std::vector<std::string>> usage_errors = {
      {"master/forcelink-master", "--duration", "1e300"},
      {"master/forcelink-master", "--duration", "nan"},
      {"master/forcelink-master", "--duration", "-1"},
      {"master/forcelink-master", "--duration", "abc"},
      {"master/forcelink-master", "--no-such-flag"},
      {"slave/forcelink-slave", "--no-such-flag"},
      {"view/forcelink-view", "--rate", "1e9"},
      {"view/forcelink-view", "--log-level", "loud"},
      {"master/forcelink-master", "--config"},  // a flag without its value
  };
  for (std::vector<std::string> argv : usage_errors) {
    argv[0] = binary(argv[0]);
    const Outcome r = run(argv);
    EXPECT_EQ(r.status, 2) << argv[1] << ": " << r.log;
    EXPECT_NE(r.log.find("--help"), std::string::npos) << r.log;  // CLI11's own message, then the hint
  }
  for (const char* flag : {"--help", "--version"}) {
    const Outcome r = run({binary("master/forcelink-master"), flag});
    EXPECT_EQ(r.status, 0) << flag << ": " << r.log;
  }
}

}  // namespace
}  // namespace forcelink
