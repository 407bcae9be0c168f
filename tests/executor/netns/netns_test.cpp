// Two hosts: two exabot_executor processes in two network namespaces joined by a veth pair
// exchange camera frames over UDPv4 ("udp" transport profile: no shared memory, which would
// otherwise cross namespaces through /dev/shm). The namespaces, the veth pair and its 10.x
// addresses exist only inside the namespaces this test makes and removes; nothing outside is
// addressed. Discovery is Fast DDS' default multicast (239.255.0.1), routed onto the veth by a
// 224.0.0.0/4 route in each namespace. Needs root (CAP_NET_ADMIN, CAP_SYS_ADMIN): skipped
// otherwise.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "exabot/testkit/test_domain.hpp"
#include "test_process.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using exabot::test::ChildProcess;
using exabot::test::TempDir;

// Runs a shell command; returns its exit status (output appended to `log`).
int sh(const std::string& cmd, const fs::path& log) {
  std::string full = cmd + " >>" + log.string() + " 2>&1";
  int st = std::system(full.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

fs::path find_ip() {
  for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"})
    if (fs::exists(p)) return p;
  return {};
}

// Removes exabot_a_<pid> / exabot_b_<pid> namespaces left by a run of this test that was
// killed (SIGKILL skips the destructors); a namespace of a live process is left alone.
void remove_stale_namespaces(const fs::path& ip, const fs::path& log) {
  std::error_code ec;
  for (auto& e : fs::directory_iterator("/var/run/netns", ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("exabot_a_", 0) != 0 && n.rfind("exabot_b_", 0) != 0) continue;
    const std::string pid = n.substr(9);
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (fs::exists("/proc/" + pid)) continue;
    sh(ip.string() + " netns del " + n, log);
  }
}

// Two namespaces a and b, veth a<->b with 10.<subnet>.1 and .2; removed at scope exit (which
// also destroys the veth pair).
class NetnsPair {
 public:
  NetnsPair(fs::path ip, const fs::path& log) : ip_(std::move(ip)), log_(log) {
    const std::string id = std::to_string(::getpid());
    ns_a_ = "exabot_a_" + id;
    ns_b_ = "exabot_b_" + id;
    veth_a_ = "exa" + id + "a";
    veth_b_ = "exa" + id + "b";
    const int subnet = 200 + static_cast<int>(::getpid() % 50);
    addr_a_ = "10.231." + std::to_string(subnet) + ".1";
    addr_b_ = "10.231." + std::to_string(subnet) + ".2";
  }
  ~NetnsPair() {
    if (made_a_) sh(ip_.string() + " netns del " + ns_a_, log_);
    if (made_b_) sh(ip_.string() + " netns del " + ns_b_, log_);
  }
  NetnsPair(const NetnsPair&) = delete;
  NetnsPair& operator=(const NetnsPair&) = delete;

  // Returns "" on success, else the command that failed.
  std::string create() {
    const std::string ip = ip_.string();
    if (sh(ip + " netns add " + ns_a_, log_) != 0) return "ip netns add " + ns_a_;
    made_a_ = true;
    if (sh(ip + " netns add " + ns_b_, log_) != 0) return "ip netns add " + ns_b_;
    made_b_ = true;
    // The pair is created inside namespace a with its peer placed directly in b: it never
    // appears in the namespace the test runs in.
    const std::vector<std::string> cmds = {
        ip + " -n " + ns_a_ + " link add " + veth_a_ + " type veth peer name " + veth_b_ + " netns " + ns_b_,
        ip + " -n " + ns_a_ + " addr add " + addr_a_ + "/24 dev " + veth_a_,
        ip + " -n " + ns_b_ + " addr add " + addr_b_ + "/24 dev " + veth_b_,
        ip + " -n " + ns_a_ + " link set lo up",
        ip + " -n " + ns_b_ + " link set lo up",
        ip + " -n " + ns_a_ + " link set " + veth_a_ + " up",
        ip + " -n " + ns_b_ + " link set " + veth_b_ + " up",
        // SPDP goes to 239.255.0.1: without a route multicast sends fail (no default route).
        ip + " -n " + ns_a_ + " route add 224.0.0.0/4 dev " + veth_a_,
        ip + " -n " + ns_b_ + " route add 224.0.0.0/4 dev " + veth_b_,
    };
    for (auto& c : cmds)
      if (sh(c, log_) != 0) return c;
    return "";
  }
  // Bytes received by b's veth end, read inside b (-1 if unreadable).
  long long rx_bytes_b() const {
    const std::string cmd = ip_.string() + " netns exec " + ns_b_ + " cat /sys/class/net/" + veth_b_ + "/statistics/rx_bytes";
    FILE* p = ::popen(cmd.c_str(), "r");
    if (p == nullptr) return -1;
    long long v = -1;
    if (std::fscanf(p, "%lld", &v) != 1) v = -1;
    ::pclose(p);
    return v;
  }
  const std::string& ns_a() const { return ns_a_; }
  const std::string& ns_b() const { return ns_b_; }

 private:
  fs::path ip_, log_;
  std::string ns_a_, ns_b_, veth_a_, veth_b_, addr_a_, addr_b_;
  bool made_a_ = false, made_b_ = false;
};

std::string image_source_yaml(const fs::path& folder) {
  return "name: netns_camera\nthreads: 2\ntransport: udp\ncomponents:\n"
         "  - name: image_source\n"
         "    plugin: {library: exabot_image_source_component, class: exabot::image_source::ImageSource}\n"
         "    parameters: {path: \"" + folder.string() + "\", rate_hz: 10.0, loop: true, encoding: rgb8}\n"
         "    remappings: {image_raw: /camera/image_raw}\n";
}

std::string probe_yaml(const fs::path& result) {
  // RELIABLE reader: a lost UDP fragment of a 1.2 MB frame is resent instead of losing the frame.
  return "name: netns_probe\nthreads: 2\ntransport: udp\ncomponents:\n"
         "  - name: probe\n"
         "    plugin: {library: exabot_interop_probe_component, class: exabot::interop::Probe}\n"
         "    parameters: {result_file: \"" + result.string() + "\", image_reliable: true, write_period_ms: 100}\n"
         "    remappings: {image: /camera/image_raw}\n";
}

TEST(TwoHosts, GivenExecutorsInTwoNetworkNamespaces_WhenCameraPublishes_ThenFramesArriveOverUdp) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to create network namespaces (ip netns add); running as uid " << ::geteuid();
  const fs::path ip = find_ip();
  if (ip.empty()) GTEST_SKIP() << "the 'ip' program (iproute2) is not installed";
  TempDir tmp("exabot_netns_");
  const fs::path setup_log = tmp.path() / "setup.log";
  // GIVEN two namespaces joined by a veth pair.
  remove_stale_namespaces(ip, setup_log);
  NetnsPair net(ip, setup_log);
  const std::string failed = net.create();
  if (!failed.empty()) {
    std::ifstream in(setup_log);
    std::stringstream ss;
    ss << in.rdbuf();
    // No permission to make namespaces (e.g. a container without CAP_SYS_ADMIN) is an
    // environment limit, not a defect of the runtime.
    GTEST_SKIP() << "cannot set up network namespaces: '" << failed << "' failed: " << ss.str();
  }
  const fs::path source = exabot::test::shared_dir() / "data/season_pair/season_00";
  const auto images = exabot::test::first_images(source, 3);
  ASSERT_EQ(images.size(), 3u) << "need 3 images in " << source;
  const fs::path frames = tmp.path() / "frames";
  fs::create_directories(frames);
  for (auto& f : images) fs::create_symlink(f, frames / f.filename());
  const fs::path camera_yaml = tmp.path() / "camera.yaml", probe_yaml_file = tmp.path() / "probe.yaml";
  const fs::path result = tmp.path() / "probe_result.txt";
  std::ofstream(camera_yaml) << image_source_yaml(frames);
  std::ofstream(probe_yaml_file) << probe_yaml(result);
  const long long rx_before = net.rx_bytes_b();
  const std::string domain = exabot::testing::claim_domain().text();  // held, not pid % n
  const std::string executor = (exabot::test::build_dir() / "bin/exabot_executor").string();

  // WHEN the camera runs in namespace a and the probe in namespace b (declared after `net`,
  // so that both processes are stopped before the namespaces are removed).
  ChildProcess probe({ip.string(), "netns", "exec", net.ns_b(), executor, probe_yaml_file.string()},
                     exabot::test::logged_to(tmp.path() / "probe.log", {"ROS_DOMAIN_ID=" + domain}));
  ChildProcess camera({ip.string(), "netns", "exec", net.ns_a(), executor, camera_yaml.string()},
                      exabot::test::logged_to(tmp.path() / "camera.log", {"ROS_DOMAIN_ID=" + domain}));
  const long long wanted = 20;  // 2 s of frames at 10 Hz after discovery
  std::map<std::string, std::string> kv;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < deadline) {
    ASSERT_TRUE(camera.running()) << "camera executor exited:\n" << camera.output_tail();
    ASSERT_TRUE(probe.running()) << "probe executor exited:\n" << probe.output_tail();
    kv = exabot::test::read_key_values(result);
    if (exabot::test::value_or(kv, "images", 0) >= wanted) break;
    std::this_thread::sleep_for(100ms);
  }
  const int camera_code = camera.terminate();
  const int probe_code = probe.terminate();
  kv = exabot::test::read_key_values(result);  // the probe rewrites it at stop()
  // Counted after both stopped: the final count includes frames that came in while they stopped.
  const long long rx_after = net.rx_bytes_b();

  // THEN the probe counted at least 20 frames of the files' size and encoding, the bytes came in
  // through b's veth, and both executors shut down cleanly.
  const long long count = exabot::test::value_or(kv, "images", 0);
  ASSERT_GE(count, wanted) << "probe result:\n" << exabot::test::value_or(kv, "images", -1) << " images\ncamera log:\n"
                           << camera.output_tail() << "\nprobe log:\n" << probe.output_tail();
  EXPECT_EQ(exabot::test::value_or(kv, "width", 0), 1024);
  EXPECT_EQ(exabot::test::value_or(kv, "height", 0), 384);
  EXPECT_EQ(kv["encoding"], "rgb8");
  EXPECT_EQ(exabot::test::value_or(kv, "data_bytes", 0), 1024LL * 384 * 3);
  ASSERT_GE(rx_before, 0);
  EXPECT_GE(rx_after - rx_before, count * 1024LL * 384 * 3) << "fewer bytes through the veth than frames received";
  EXPECT_EQ(camera_code, 0) << camera.output_tail();
  EXPECT_EQ(probe_code, 0) << probe.output_tail();
}

}  // namespace
