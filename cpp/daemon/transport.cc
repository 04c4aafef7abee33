#include "dexplore/daemon/transport.h"

#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>

namespace dexplore {

void MemoryBus::Subscribe(const std::string& pattern, Handler handler) {
  subscriptions_.push_back({std::regex(pattern), std::move(handler)});
}

void MemoryBus::Publish(const std::string& channel, const uint8_t* data, size_t size) {
  Message m{channel, std::vector<uint8_t>(data, data + size)};
  history_.push_back(m);
  queue_.push_back(std::move(m));
}

int MemoryBus::Deliver(int max_messages) {
  int delivered = 0;
  while (!queue_.empty() && delivered < max_messages) {
    const Message m = std::move(queue_.front());
    queue_.pop_front();
    for (const Subscription& s : subscriptions_)
      if (std::regex_match(m.channel, s.pattern)) s.handler(m.channel, m.data.data(), m.data.size());
    ++delivered;
  }
  return delivered;
}

int64_t UdpDropsOf(const std::string& proc_net_udp, const std::vector<uint64_t>& inodes) {
  // Columns: sl local rem st tx:rx tr:when retrnsmt uid timeout inode ref pointer drops
  std::istringstream lines(proc_net_udp);
  std::string line;
  std::getline(lines, line);  // header
  int64_t total = 0;
  bool found = false;
  while (std::getline(lines, line)) {
    std::istringstream f(line);
    std::string col[13];
    int n = 0;
    while (n < 13 && f >> col[n]) ++n;
    if (n < 13) continue;
    try {
      const uint64_t inode = std::stoull(col[9]);
      if (std::find(inodes.begin(), inodes.end(), inode) == inodes.end()) continue;
      total += std::stoll(col[12]);
      found = true;
    } catch (const std::exception&) {
      continue;
    }
  }
  return found ? total : -1;
}

int64_t UdpDropsOfThisProcess() {
  std::vector<uint64_t> inodes;
  DIR* dir = opendir("/proc/self/fd");
  if (dir == nullptr) return -1;
  while (dirent* e = readdir(dir)) {
    char target[128];
    const std::string path = std::string("/proc/self/fd/") + e->d_name;
    const ssize_t len = readlink(path.c_str(), target, sizeof target - 1);
    if (len <= 0) continue;
    target[len] = '\0';
    unsigned long long inode = 0;
    if (std::sscanf(target, "socket:[%llu]", &inode) == 1) inodes.push_back(inode);
  }
  closedir(dir);
  int64_t total = -1;
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream in(table);
    if (!in) continue;
    std::stringstream text;
    text << in.rdbuf();
    const int64_t drops = UdpDropsOf(text.str(), inodes);
    if (drops >= 0) total = std::max<int64_t>(total, 0) + drops;
  }
  return total;
}

}  // namespace dexplore
