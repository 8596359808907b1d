#include "common/app/startup_check.hpp"

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>

#include <yaml-cpp/yaml.h>

#include "common/app/cli.hpp"

namespace forcelink::app {

void CheckReport::check(const std::string& what, const std::function<std::string()>& check) {
  try {
    passed(check());
  } catch (const std::exception& e) {
    problem(what + ": " + e.what());
  }
}

bool CheckReport::failed() const {
  for (const auto& line : lines_)
    if (line.kind == Kind::kProblem) return true;
  return false;
}

int CheckReport::print(const std::string& program) const {
  for (const auto& line : lines_) {
    const char* mark = line.kind == Kind::kPassed    ? "ok     "
                       : line.kind == Kind::kWarning ? "warning"
                                                     : "error  ";
    std::printf("%s %s\n", mark, line.text.c_str());
  }
  if (failed()) {
    std::fprintf(stderr,
                 "%s: error: --check found what would stop it from starting (the lines marked error)\n",
                 program.c_str());
    return static_cast<int>(ProcessExit::kConfig);
  }
  std::printf("would run: %s\n", would_run_.c_str());
  return static_cast<int>(ProcessExit::kSuccess);
}

void check_tls(CheckReport& report, const TlsSettings& settings, TlsSide side) {
  if (!settings.enabled()) return report.passed("tls: off (in the clear)");
  report.check("tls", [&] {
    make_tls_context(settings, side);
    return "tls: " + settings.cert_file + " with its key " + settings.key_file + ", verified against " +
           settings.ca_file;
  });
}

namespace {
void collect_device_paths(const YAML::Node& node, std::set<std::string>& paths) {
  if (node.IsScalar() && node.Scalar().rfind("/dev/", 0) == 0) paths.insert(node.Scalar());
  if (node.IsMap())
    for (const auto& item : node) collect_device_paths(item.second, paths);
  if (node.IsSequence())
    for (const auto& item : node) collect_device_paths(item, paths);
}

std::string device_node_problem(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return std::string(std::strerror(errno)) +
           (errno == ENOENT ? " (the board's driver not loaded or configured? forcelink-daq list)" : "");
  if (!S_ISCHR(st.st_mode)) return "not a character device";
  if (::access(path.c_str(), R_OK | W_OK) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    return std::string("this user may not read and write it (mode ") + mode + ", group " +
           std::to_string(st.st_gid) + ": a udev rule gives a board to the group iocard; add the user to it)";
  }
  return "";
}
}  // namespace

void check_device_nodes(CheckReport& report, const std::string& effective_yaml) {
  std::set<std::string> paths;
  collect_device_paths(YAML::Load(effective_yaml), paths);
  for (const auto& path : paths) {
    const std::string problem = device_node_problem(path);
    if (problem.empty())
      report.passed("device " + path + ": present, readable and writable by this user");
    else
      report.problem("device " + path + ": " + problem);
  }
}

namespace {
/// CAP_SYS_NICE in the effective set (its bit in /proc/self/status's CapEff), without libcap.
bool has_cap_sys_nice() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("CapEff:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> 23) & 1u;
  return false;
}
}  // namespace

void check_realtime_priority(CheckReport& report, int priority, const std::string& key) {
  if (priority <= 0) return report.passed(key + ": 0 (normal scheduling)");
  struct rlimit limit {};
  ::getrlimit(RLIMIT_RTPRIO, &limit);
  const bool by_limit = limit.rlim_cur == RLIM_INFINITY || limit.rlim_cur >= static_cast<rlim_t>(priority);
  if (by_limit || has_cap_sys_nice())
    return report.passed(key + ": SCHED_FIFO " + std::to_string(priority) + " permitted (" +
                         (by_limit ? "RLIMIT_RTPRIO" : "CAP_SYS_NICE") + ")");
  report.warning(key + ": SCHED_FIFO " + std::to_string(priority) + " would be refused (RLIMIT_RTPRIO " +
                 std::to_string(limit.rlim_cur) +
                 ", no CAP_SYS_NICE): it would run at normal priority (the unit sets LimitRTPRIO)");
}

}  // namespace forcelink::app
