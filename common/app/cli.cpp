#include "common/app/cli.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <memory>

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "common/error.hpp"

namespace forcelink {
namespace {

/// syslog's priority of a spdlog level (sd-daemon.h's SD_ERR … SD_DEBUG: 3 … 7).
char syslog_priority(spdlog::level::level_enum level) {
  switch (level) {
    case spdlog::level::critical:
      return '2';
    case spdlog::level::err:
      return '3';
    case spdlog::level::warn:
      return '4';
    case spdlog::level::info:
      return '6';
    default:
      return '7';
  }
}

/// The pattern flag %* : "<N>", the prefix journald reads as the line's priority (SyslogLevelPrefix=yes).
class SyslogPriorityFlag : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&, spdlog::memory_buf_t& dest) override {
    const char prefix[] = {'<', syslog_priority(msg.level), '>'};
    dest.append(prefix, prefix + sizeof prefix);
  }
  [[nodiscard]] std::unique_ptr<custom_flag_formatter> clone() const override {
    return std::make_unique<SyslogPriorityFlag>();
  }
};

}  // namespace

bool stderr_is_journal() {
  const char* stream = std::getenv("JOURNAL_STREAM");
  unsigned long device = 0, inode = 0;
  if (stream == nullptr || std::sscanf(stream, "%lu:%lu", &device, &inode) != 2) return false;
  struct stat st {};
  if (::fstat(STDERR_FILENO, &st) != 0) return false;
  return st.st_dev == device && st.st_ino == inode;
}

void setup_logging(const std::string& program, const std::string& level) {
  auto logger = spdlog::stderr_color_mt(program);
  if (stderr_is_journal()) {
    auto formatter = std::make_unique<spdlog::pattern_formatter>();
    formatter->add_flag<SyslogPriorityFlag>('*').set_pattern("%*[" + program + "] %l %v");
    logger->set_formatter(std::move(formatter));
  } else {
    logger->set_pattern("%H:%M:%S.%e [" + program + "] %^%l%$ %v");
  }
  logger->set_level(spdlog::level::from_str(level));
  spdlog::set_default_logger(logger);
}

int run_main(const std::string& program, const std::function<int()>& body) {
  // An error's line is the journal's priority 3 when stderr is the journal, as the logger's are.
  const char* priority = stderr_is_journal() ? "<3>" : "";
  try {
    return body();
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s%s: error: %s\n", priority, program.c_str(), e.what());
    return static_cast<int>(ProcessExit::kConfig);
  } catch (const DeviceError& e) {
    std::fprintf(stderr, "%s%s: error: %s\n", priority, program.c_str(), e.what());
    return static_cast<int>(ProcessExit::kDevice);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s%s: error: %s\n", priority, program.c_str(), e.what());
    return static_cast<int>(ProcessExit::kFailure);
  }
}

}  // namespace forcelink
