// bus_bench --pub VENDOR --sub VENDOR --size BYTES --iterations N
// Round-trip latency between two processes on this host through ece::bus, and the same
// ping-pong written directly against the vendor APIs (raw) in the same run, alternating
// raw/bus blocks so that machine noise hits both alike. Prints one JSON object.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <random>

namespace {

std::string peerPath(const std::string& self_dir, const std::string& vendor) {
  return self_dir + "/bench_peer_" + vendor;
}

// Runs one ping-pong block and returns the ping's round trips [us].
std::vector<double> block(const std::string& dir, const std::string& pub, const std::string& sub,
                          const std::string& mode, std::size_t size, int iterations) {
  const std::string size_s = std::to_string(size), iter_s = std::to_string(iterations);
  const pid_t pong = fork();
  if (pong == 0) {
    const std::string exe = peerPath(dir, sub);
    execl(exe.c_str(), exe.c_str(), "pong", "--mode", mode.c_str(), "--size", size_s.c_str(), nullptr);
    _exit(127);
  }
  const std::string cmd = peerPath(dir, pub) + " ping --mode " + mode + " --size " + size_s + " --iterations " + iter_s;
  FILE* f = popen(cmd.c_str(), "r");
  std::string out;
  char buf[65536];
  while (f && fgets(buf, sizeof buf, f)) out += buf;
  const int rc = f ? pclose(f) : -1;
  kill(pong, SIGTERM);
  waitpid(pong, nullptr, 0);
  if (rc != 0 || out.empty()) throw std::runtime_error(mode + " block " + pub + "->" + sub + " failed");
  return nlohmann::json::parse(out).get<std::vector<double>>();
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ECE bus latency benchmark"};
  std::string pub = "fastdds", sub = "fastdds";
  std::size_t size = 100;
  int iterations = 1000, blocks = 4;
  app.add_option("--pub", pub, "vendor of the pinging (publishing) process")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--sub", sub, "vendor of the echoing (subscribing) process")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--size", size, "payload bytes");
  app.add_option("--iterations", iterations, "round trips per mode");
  app.add_option("--blocks", blocks, "alternating raw/bus blocks (even)");
  CLI11_PARSE(app, argc, argv);
  // Each block runs in a domain of its own so leftover discovery cannot mix blocks.
  std::random_device rd;
  const int domain_base = 180 + static_cast<int>(rd() % 40);
  const std::string self = argv[0];
  const std::string dir = self.substr(0, self.find_last_of('/') == std::string::npos ? 0 : self.find_last_of('/'));
  std::vector<double> bus, raw;
  try {
    for (int b = 0; b < blocks; ++b) {
      setenv("ECE_DOMAIN_ID", std::to_string(domain_base + b).c_str(), 1);
      const bool raw_block = b % 2 == 0;
      auto v = block(dir.empty() ? "." : dir, pub, sub, raw_block ? "raw" : "bus", size,
                     std::max(1, iterations * 2 / blocks));
      (raw_block ? raw : bus).insert((raw_block ? raw : bus).end(), v.begin(), v.end());
    }
  } catch (const std::exception& e) {
    std::cerr << "bus_bench: " << e.what() << "\n";
    return 1;
  }
  const double med = percentile(bus, 0.5), raw_med = percentile(raw, 0.5);
  nlohmann::json j = {{"pub", pub},
                      {"sub", sub},
                      {"size", size},
                      {"iterations", bus.size()},
                      {"median_us", med},
                      {"p99_us", percentile(bus, 0.99)},
                      {"raw_median_us", raw_med},
                      {"raw_p99_us", percentile(raw, 0.99)},
                      {"overhead_ratio", med / raw_med}};
  std::cout << j.dump() << std::endl;
  return 0;
}
