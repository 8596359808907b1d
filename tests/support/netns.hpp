#pragma once
// Two network namespaces joined by a veth pair — two hosts on one machine — for tests that pull the cable
// (`ip link set DEV down`) or throttle the link (tc tbf). Needs root (CI runs as root); where namespaces
// are not permitted, ok() is false and why_not() says why, and the test skips saying so.
#include <fcntl.h>
#include <sched.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace forcelink::testing {

class NetnsPair {
 public:
  NetnsPair() {
    const std::string tag = std::to_string(::getpid() % 100000);
    a_ = "flk" + tag + "a";
    b_ = "flk" + tag + "b";
    if (::geteuid() != 0) {
      why_not_ = "network namespaces need root";
      return;
    }
    if (ip_.empty()) {
      why_not_ = "no ip command (iproute2)";
      return;
    }
    teardown();  // left over from a killed run
    ok_ = run("netns add " + a_) && run("netns add " + b_) &&
          run("link add " + a_ + " type veth peer name " + b_) && run("link set " + a_ + " netns " + a_) &&
          run("link set " + b_ + " netns " + b_) && in(a_, "addr add " + kAddressA + "/24 dev " + a_) &&
          in(b_, "addr add " + kAddressB + "/24 dev " + b_) && in(a_, "link set " + a_ + " up") &&
          in(b_, "link set " + b_ + " up") && in(a_, "link set lo up") && in(b_, "link set lo up");
    if (!ok_) why_not_ = "creating the namespaces and the veth pair failed (see the ip messages above)";
  }
  ~NetnsPair() { teardown(); }
  NetnsPair(const NetnsPair&) = delete;
  NetnsPair& operator=(const NetnsPair&) = delete;

  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] const std::string& why_not() const { return why_not_; }
  [[nodiscard]] const std::string& a() const { return a_; }  ///< the master's host
  [[nodiscard]] const std::string& b() const { return b_; }  ///< the slave's host
  static inline const std::string kAddressA = "10.231.77.1", kAddressB = "10.231.77.2";

  /// argv run inside namespace ns (ip netns exec execs it: the pid is the program's).
  [[nodiscard]] std::vector<std::string> exec_in(const std::string& ns, std::vector<std::string> argv) const {
    std::vector<std::string> out{ip_, "netns", "exec", ns};
    out.insert(out.end(), argv.begin(), argv.end());
    return out;
  }
  /// Pulls (or plugs back) the cable at host ns's end.
  bool set_link(const std::string& ns, bool up) const {
    return in(ns, "link set " + ns + (up ? " up" : " down"));
  }
  /// A token-bucket bandwidth cap on host ns's outgoing side.
  bool throttle(const std::string& ns, const std::string& tbf_args) const {
    return sh(ip_ + " netns exec " + ns + " tc qdisc add dev " + ns + " root tbf " + tbf_args);
  }
  /// Moves the calling thread into namespace ns (sockets it opens afterwards live there).
  [[nodiscard]] bool enter(const std::string& ns) const {
    const int fd = ::open(("/var/run/netns/" + ns).c_str(), O_RDONLY);
    if (fd < 0) return false;
    const bool entered = ::setns(fd, CLONE_NEWNET) == 0;
    ::close(fd);
    return entered;
  }

 private:
  static std::string find_ip() {
    for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"})
      if (::access(p, X_OK) == 0) return p;
    return "";
  }
  static bool sh(const std::string& cmd) { return std::system(cmd.c_str()) == 0; }
  bool run(const std::string& args) const { return sh(ip_ + " " + args); }
  bool in(const std::string& ns, const std::string& args) const { return sh(ip_ + " -n " + ns + " " + args); }
  void teardown() const {
    for (const auto& ns : {a_, b_}) {
      sh(ip_ + " netns pids " + ns + " 2>/dev/null | xargs -r kill -9 2>/dev/null");
      sh(ip_ + " netns del " + ns + " 2>/dev/null");
    }
  }

  std::string ip_ = find_ip();
  std::string a_, b_;
  bool ok_ = false;
  std::string why_not_;
};

}  // namespace forcelink::testing
