// dexplored: one robot's exploration planner on LCM. See RobotNode for the
// logic and channels.h for the channels; `dexplored --help` for usage.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <poll.h>
#include <stdexcept>
#include <string>
#include <vector>

#include "dexplore/daemon/daemon_config.h"
#include "dexplore/daemon/robot_node.h"
#include "dexplore/planners/planner_factory.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

// The policy file of `--method marvel` when marvel.weights is empty: the one
// installed beside this executable (the Python package's dexplore/rl/, or a
// CMake install's share/dexplore/).
std::string ShippedPolicy() {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    for (const char* relative : {"../rl/marvel_policy.npz", "../share/dexplore/marvel_policy.npz"}) {
      const std::filesystem::path candidate = exe.parent_path() / relative;
      if (std::filesystem::is_regular_file(candidate, error)) return candidate.lexically_normal().string();
    }
  }
  throw std::invalid_argument("marvel.weights is empty and no shipped policy lies beside dexplored "
                              "(../rl/ or ../share/dexplore/marvel_policy.npz); pass --set marvel.weights=FILE");
}

class LcmTransport final : public dexplore::Transport {
 public:
  explicit LcmTransport(lcm::LCM* lcm) : lcm_(lcm) {}
  using Transport::Publish;
  void Publish(const std::string& channel, const uint8_t* data, size_t size) override {
    if (lcm_->publish(channel, data, static_cast<unsigned int>(size)) != 0)
      std::cerr << "dexplored: publishing on " << channel << " failed" << std::endl;
  }
  /// LCM's udpm provider reads its multicast socket in this process: the
  /// kernel's drop counter of our UDP sockets is what never reached us.
  int64_t KernelDrops() const override { return dexplore::UdpDropsOfThisProcess(); }

 private:
  lcm::LCM* lcm_;
};

struct Handler {
  dexplore::RobotNode* node;
  dexplore::Side side;  // which LCM the message came through: the node trusts the robot side only
  // OnMessage contains its own errors (counted in status_t.errors); nothing may
  // unwind through liblcm's C frames, which would end the process.
  void Handle(const lcm::ReceiveBuffer* rbuf, const std::string& channel) noexcept {
    node->OnMessage(side, channel, static_cast<const uint8_t*>(rbuf->data), rbuf->data_size);
  }
};

// Waits up to timeout_ms for either LCM and handles one message from each
// that has one: 0 (handled or timed out), -1 if polling or handling failed.
// The order across the two does not matter: lockstep orders a tick's radio
// deliveries before its scan with the RADIO_TICK marker (RobotNode).
int HandleEither(lcm::LCM& robot, lcm::LCM& radio, int timeout_ms) {
  pollfd fds[2] = {{robot.getFileno(), POLLIN, 0}, {radio.getFileno(), POLLIN, 0}};
  const int ready = poll(fds, 2, timeout_ms);
  if (ready <= 0) return ready < 0 && errno != EINTR ? -1 : 0;
  for (int k = 0; k < 2; ++k)
    if ((fds[k].revents & POLLIN) != 0 && (k == 0 ? robot : radio).handle() != 0) return -1;
  return 0;
}

// The node, for the last words of a dying daemon (StopOnTerminate).
dexplore::RobotNode* g_node = nullptr;

// An exception nothing caught, or a noexcept broken: the robot must not drive
// on to its last goal, so the STOP goal goes out before the abort.
[[noreturn]] void StopOnTerminate() {
  static volatile std::sig_atomic_t once = 0;
  if (!once && g_node != nullptr) {
    once = 1;
    std::cerr << "dexplored: fatal error: stopping the robot" << std::endl;
    try {
      g_node->Shutdown();
    } catch (...) {
    }
  }
  std::abort();
}

const char* kUsage = R"(usage: dexplored [--config FILE] [--set KEY=VALUE]... [options]

One robot's exploration daemon: subscribes to its pose and scans (or a
ready-made map) and to its peers' plans, map tiles and beacons on LCM; plans
with the chosen method; publishes a navigation goal, its plan, map tiles, a
beacon and a status heartbeat. Stops cleanly on SIGINT / SIGTERM.

options:
  --config FILE        key = value file ([group] headers allowed); flags override it
  --set KEY=VALUE      set one key, e.g. --set mcts.min_root_visits=48 (repeatable)
  --robot-id N         this robot's index in the team            (key robot_id)
  --num-robots N       team size                                 (key num_robots)
  --method NAME        exploration method, see --list-methods    (key method)
  --lcm-url URL        the radio (peers' plans, tiles, beacons), e.g. udpm://239.255.76.67:7667?ttl=1
                       (key lcm_url)
  --robot-lcm-url URL  the robot's own I/O, host-local [udpm://239.255.76.68:7668?ttl=0] (key robot_lcm_url)
  --key FILE           authenticate radio messages with this team key file (dexplore keygen;
                       mode 0600); keys gossip.authenticate = true, gossip.key_file = FILE
  --verbose            log decisions (twice: more)
  --print-config       print the effective configuration and exit
  --list-keys          print every configuration key and exit
  --list-methods       print the method names and exit
  -h, --help           this help

Required: map.width, map.height (cells), map.resolution (m), map.origin_x/y (m):
the team's shared map grid. Channels (prefix DX, robot i), robot side
(--robot-lcm-url): DX<i>_POSE, DX<i>_SCAN and DX<i>_GOAL_RESULT (the navigation
stack's verdict on a goal: an unreachable one is blacklisted) in; DX<i>_GOAL and
DX<i>_STATUS out. Radio side (--lcm-url): DX<i>_TX_PLAN|MAP|BEACON out; peers'
messages on DX<i>_RX<j>_PLAN|MAP|BEACON (radio = world) or DX<j>_TX_* (radio =
direct) in. A robot channel heard on the radio is rejected (wrong_side).
)";

}  // namespace

int main(int argc, char** argv) {
  dexplore::DaemonConfig config;
  bool print_config = false;
  std::vector<std::pair<std::string, std::string>> sets;
  std::string config_file;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
        return argv[++i];
      };
      if (arg == "-h" || arg == "--help") {
        std::cout << kUsage;
        return 0;
      } else if (arg == "--config") {
        config_file = value();
      } else if (arg == "--set") {
        const std::string kv = value();
        const size_t eq = kv.find('=');
        if (eq == std::string::npos) throw std::invalid_argument("--set " + kv + ": expected KEY=VALUE");
        sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
      } else if (arg == "--robot-id") {
        sets.emplace_back("robot_id", value());
      } else if (arg == "--num-robots") {
        sets.emplace_back("num_robots", value());
      } else if (arg == "--method") {
        sets.emplace_back("method", value());
      } else if (arg == "--lcm-url") {
        sets.emplace_back("lcm_url", value());
      } else if (arg == "--robot-lcm-url") {
        sets.emplace_back("robot_lcm_url", value());
      } else if (arg == "--key") {
        sets.emplace_back("gossip.key_file", value());
        sets.emplace_back("gossip.authenticate", "true");
      } else if (arg == "--verbose" || arg == "-v") {
        sets.emplace_back("verbose", "__inc__");
      } else if (arg == "--print-config") {
        print_config = true;
      } else if (arg == "--list-keys") {
        for (const auto& k : dexplore::DaemonConfig::Keys()) std::cout << k << "\n";
        return 0;
      } else if (arg == "--list-methods") {
        for (const auto& m : dexplore::MethodNames()) std::cout << m << "\n";
        return 0;
      } else {
        throw std::invalid_argument("unknown option '" + arg + "'; see dexplored --help");
      }
    }
    if (!config_file.empty()) config.LoadFile(config_file);
    for (const auto& [key, val] : sets) {
      if (val == "__inc__") config.verbose += 1;
      else config.Set(key, val);
    }
    config.Validate();
    if (dexplore::TraitsOf(config.method).planner == dexplore::PlannerKind::kMarvel &&
        config.method_params.marvel.weights.empty())
      config.method_params.marvel.weights = ShippedPolicy();
  } catch (const std::exception& e) {
    std::cerr << "dexplored: error: " << e.what() << std::endl;
    return 2;
  }
  if (print_config) {
    std::cout << config.Dump();
    return 0;
  }

  lcm::LCM lcm(config.lcm_url);  // the radio
  lcm::LCM robot_lcm(config.robot_lcm_url);
  for (const auto& [bus, url] : {std::pair<lcm::LCM*, std::string>{&lcm, config.lcm_url}, {&robot_lcm, config.robot_lcm_url}}) {
    if (bus->good()) continue;
    std::cerr << "dexplored: error: cannot create LCM for url '" << url
              << "'; for udpm:// the host needs a multicast route (e.g. ip route add 224.0.0.0/4 dev lo)"
              << std::endl;
    return 3;
  }
  LcmTransport transport(&lcm);
  LcmTransport robot_transport(&robot_lcm);
  std::unique_ptr<dexplore::RobotNode> node;
  try {
    node = std::make_unique<dexplore::RobotNode>(config, &robot_transport, &transport);
  } catch (const std::exception& e) {
    std::cerr << "dexplored: error: " << e.what() << std::endl;
    return 2;
  }
  Handler handler{node.get(), dexplore::Side::kRadio};
  Handler robot_handler{node.get(), dexplore::Side::kRobot};
  for (const std::string& pattern : node->RadioSubscriptions()) {
    lcm::Subscription* sub = lcm.subscribe(pattern, &Handler::Handle, &handler);
    if (sub != nullptr) sub->setQueueCapacity(10000);
  }
  for (const std::string& pattern : node->RobotSubscriptions()) {
    lcm::Subscription* sub = robot_lcm.subscribe(pattern, &Handler::Handle, &robot_handler);
    if (sub != nullptr) sub->setQueueCapacity(10000);
  }

  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  std::cerr << "dexplored: robot " << config.robot_id << " of " << config.num_robots << ", method " << config.method
            << ", map " << config.map.width << "x" << config.map.height << " cells at " << config.map.resolution
            << " m, radio lcm '" << config.lcm_url << "', robot lcm '" << config.robot_lcm_url << "'" << std::endl;
  int status = 0;
  g_node = node.get();
  std::set_terminate(StopOnTerminate);
  auto last_announce = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  int failed_passes = 0;  // consecutive loop passes that threw
  while (!g_stop) {
    try {
      // Announcements until the first tick, then a heartbeat: a status at least
      // every 0.5 s of wall time, so a bridge's watchdog (daemon_timeout_s) sees a
      // live daemon while no sensor tick comes.
      if (std::chrono::steady_clock::now() - last_announce > std::chrono::milliseconds(500)) {
        if (node->started()) node->Heartbeat();
        else node->Announce();
        last_announce = std::chrono::steady_clock::now();
      }
      const int r = HandleEither(robot_lcm, lcm, 100);
      if (r < 0) {
        if (g_stop) break;  // interrupted by the signal
        std::cerr << "dexplored: error: LCM handle failed" << std::endl;
        status = 1;
        break;
      }
      failed_passes = 0;
    } catch (const std::exception& e) {
      node->ReportError("the main loop", e.what());  // counted in status_t.errors; the loop runs on ...
      if (++failed_passes >= 100) {                  // ... unless it cannot get through a single pass any more
        std::cerr << "dexplored: error: the main loop failed 100 times in a row; stopping" << std::endl;
        status = 1;
        break;
      }
    }
  }
  try {
    node->Shutdown();  // the STOP goal, on a signal or a fatal LCM error alike
  } catch (const std::exception& e) {
    std::cerr << "dexplored: error while stopping: " << e.what() << std::endl;
    status = 1;
  }
  g_node = nullptr;
  return status;
}
