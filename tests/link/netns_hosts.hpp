// Test helper: two "hosts" on this machine (network namespaces joined by a
// veth pair), entering a namespace from a thread, and the real motion_node
// binary started inside one. Needs root and `ip netns`.
#pragma once

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "tt/core/time.hpp"
#include "wait_for.hpp"

namespace tt::testing {

inline bool runQuiet(const std::string& cmd) {
  return std::system((cmd + " >/dev/null 2>&1").c_str()) == 0;
}

/// Namespace `ns_a` holds `addr_a`, `ns_b` every address of `addrs_b` (all
/// /24 on one veth pair). Removed in the destructor, so also when an
/// assertion fails.
struct TwoHosts {
  bool ok = false;
  std::string why;
  std::string ns_a, ns_b;
  TwoHosts(std::string a, std::string b, const std::string& veth_a, const std::string& veth_b,
           const std::string& addr_a, const std::vector<std::string>& addrs_b)
      : ns_a(std::move(a)), ns_b(std::move(b)) {
    teardown();  // leftovers of a crashed run with the same pid
    if (!runQuiet("ip netns add " + ns_a) || !runQuiet("ip netns add " + ns_b)) {
      why = "cannot create network namespaces (ip netns add failed)";
      return;
    }
    std::vector<std::string> steps = {
        "ip link add " + veth_a + " type veth peer name " + veth_b,
        "ip link set " + veth_a + " netns " + ns_a,
        "ip link set " + veth_b + " netns " + ns_b,
        "ip -n " + ns_a + " addr add " + addr_a + "/24 dev " + veth_a,
    };
    for (const auto& addr : addrs_b) {
      steps.push_back("ip -n " + ns_b + " addr add " + addr + "/24 dev " + veth_b);
    }
    for (const auto& s : {"ip -n " + ns_a + " link set lo up", "ip -n " + ns_b + " link set lo up",
                          "ip -n " + ns_a + " link set " + veth_a + " up",
                          "ip -n " + ns_b + " link set " + veth_b + " up"}) {
      steps.push_back(s);
    }
    for (const auto& s : steps) {
      if (!runQuiet(s)) {
        why = "setup step failed: " + s;
        return;
      }
    }
    // Wait for both ends to report carrier.
    ok = waitFor(
        [&] {
          return runQuiet("ip -n " + ns_a + " link show " + veth_a + " | grep -q LOWER_UP") &&
                 runQuiet("ip -n " + ns_b + " link show " + veth_b + " | grep -q LOWER_UP");
        },
        10);
    if (!ok) why = "veth pair did not come up (no LOWER_UP)";
  }
  ~TwoHosts() { teardown(); }
  TwoHosts(const TwoHosts&) = delete;
  TwoHosts& operator=(const TwoHosts&) = delete;
  void teardown() const {
    runQuiet("ip netns del " + ns_a);
    runQuiet("ip netns del " + ns_b);
  }
};

/// Moves the calling thread into a namespace; threads it starts inherit it.
class InNamespace {
 public:
  explicit InNamespace(const std::string& name) {
    home_ = ::open("/proc/thread-self/ns/net", O_RDONLY);
    const int target = ::open(("/var/run/netns/" + name).c_str(), O_RDONLY);
    ok_ = home_ >= 0 && target >= 0 && ::setns(target, CLONE_NEWNET) == 0;
    if (target >= 0) ::close(target);
  }
  ~InNamespace() {
    if (home_ >= 0) {
      ::setns(home_, CLONE_NEWNET);
      ::close(home_);
    }
  }
  InNamespace(const InNamespace&) = delete;
  InNamespace& operator=(const InNamespace&) = delete;
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  int home_ = -1;
  bool ok_ = false;
};

inline std::string motionNodeBinary() {
  return std::string(TT_BINARY_DIR) + "/motion_node/app/motion_node";
}

/// motion_node started with `ip netns exec` (which execs, so the pid is
/// motion_node's), its stdout and stderr in `out`.
struct MotionProcess {
  pid_t pid = -1;
  std::string out_path;
  MotionProcess(const std::string& ns, const std::string& config_dir, const std::string& record,
                const std::string& out)
      : out_path(out) {
    const std::string binary = motionNodeBinary();
    pid = ::fork();
    if (pid == 0) {
      const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::execlp("ip", "ip", "netns", "exec", ns.c_str(), binary.c_str(), "--config-dir",
               config_dir.c_str(), "--record", record.c_str(), "--print-every", "0",
               "--stats-interval", "0", static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  MotionProcess(const MotionProcess&) = delete;
  MotionProcess& operator=(const MotionProcess&) = delete;
  int stop(int signal) {
    if (pid <= 0) return -1;
    ::kill(pid, signal);
    int status = 0;
    ::waitpid(pid, &status, 0);
    pid = -1;
    return status;
  }
  ~MotionProcess() { stop(SIGKILL); }
  [[nodiscard]] std::string output() const {
    std::ifstream in(out_path);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
};

}  // namespace tt::testing
