// logger_bench: does a real logger process record everything at rate, how fast does it write
// compared with the disk, and does its memory stay bounded?
//
//   logger_bench --publishers P --rate HZ --seconds S --out FILE [--cloud-hz H] [--cloud-bytes B]
//                [--size B] [--logger-vendor fastdds|cyclonedds] [--vendor fastdds|cyclonedds]
//                [--domain N] [--logger-set key=value]... [--dd-mb N] [--settle S] [--timeout S]
//
// What it does, in order:
//  1. dd's sequential write speed in the folder of FILE (dd if=/dev/zero of=DIR/dd.tmp bs=1M
//     count=N conv=fdatasync; the file is removed), before anything else runs.
//  2. Starts ece_logger_<logger-vendor> (fastdds by default) from this binary's folder
//     (build/bin; --logger PATH overrides) on --domain (53 by default) with
//     output_dir = a work folder next to FILE, discover_s = --discover-s (0.2), and every
//     --logger-set, and waits for its "writing PATH" line.
//  3. P writers bench/logger/p0 .. p<P-1> of ece::msg::BenchPing (sequence_number 1, 2, ...;
//     a --size byte payload) at --rate Hz each, and with --cloud-hz > 0 one writer
//     bench/logger/cloud of ece::msg::PointCloud (--cloud-bytes of x, y, z, intensity float32
//     points; the first 8 bytes of data, point 0's x and y, carry its sequence number 1, 2, ...
//     little endian). Writer QoS: reliable, volatile, KEEP_ALL, so nothing is lost by QoS; the
//     topics are outside the registry, so the logger finds them by discovery and reads them
//     reliable keep-all too (README "What it reads"). Publishing starts once every writer has
//     matched the logger's reader (--match-timeout), plus 0.5 s; each writer runs on its own
//     thread, paced by absolute time (sleep_until t0 + k / rate: a late sample does not shift
//     the next ones), the streams' phases spread over a period. A write the vendor refuses
//     (a full keep-all history after 2 s of blocking) is retried with the same sequence
//     number and counted in write_failures.
//  4. Waits --settle seconds, then until the logger has written every sample: the logger
//     flushes within flush_interval_s of a write, so once its file grows by less than
//     64 KiB over flush_interval_s + 0.5 s, the per-topic counts of the file as it is on
//     disk are read; done when they reach what was published, or when two reads a quiet
//     window apart show no progress, or at --drain-timeout ("drain" in the JSON). A logger
//     that fell behind holds received samples in its readers' queues, and SIGTERM drops
//     them (main.cpp stops the readers, then closes the file). Then SIGTERM, its exit
//     (code 0 expected), and its file moved to FILE.
//  5. Reads FILE back with ece::mcap::Reader and decodes every bench message's own sequence
//     number: per writer, `written` = distinct sequence numbers 1..published in the file,
//     `lost` = published - written, and duplicates, out-of-order and unexpected numbers.
//
// The logger's memory is sampled (/proc/PID/status VmRSS and RssAnon) every 20 ms from its
// start to its exit, its CPU time (/proc/PID/stat) and the host's load average at the start
// and end; logger_rss_start_mb is the value just before publishing, the peak is
// compared with what recorder.hpp's "Memory" comment bounds the MCAP writer to:
// recorder_bound_mb = 2 x the largest chunk (its uncompressed size: chunk_mb plus the message
// that crossed it) + 64 KiB + 150 B per chunk of the file.
//
// Output: progress on stderr (one line per second), one JSON object on stdout. Units: MB =
// 10^6 bytes, MB/s over publish_s (the first sample's due time to the last write).
// Exit codes: 0 every sample recorded once and in order; 1 a check failed (lost > 0, written
// < published, duplicates, ...: the JSON is still printed); 2 bad arguments; 3 the run could
// not be done (no logger binary, a logger that exits early or never matches, dd failing,
// ...); 4 the overall --timeout passed; 130 interrupted.
//
// logger_bench publishes with Fast DDS, logger_bench_cyclonedds with Cyclone DDS; --vendor
// runs the other binary (next to this one) with the same arguments.
#include "common/bus/bus.hpp"
#include "common/mcap/mcap.hpp"
#include "tests/support/child_process.hpp"

#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace std::chrono_literals;
namespace bus = ece::bus;
namespace msg = ece::msg;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;

constexpr const char* kVendor = ECE_BENCH_VENDOR;
constexpr const char* kSmallType = "ece::msg::BenchPing";
constexpr const char* kCloudType = "ece::msg::PointCloud";
constexpr double kMB = 1e6;

enum Exit { kOk = 0, kCheckFailed = 1, kBadArgs = 2, kRunFailed = 3, kTimedOut = 4, kInterrupted = 130 };

// A failure that ends the run: main prints it and exits with `code`.
struct BenchError : std::runtime_error {
  BenchError(const std::string& what, int c = kRunFailed) : std::runtime_error(what), code(c) {}
  int code;
};

std::atomic<bool> g_interrupted{false};
std::atomic<pid_t> g_logger_pid{-1};  // for the watchdog's SIGKILL
std::mutex g_stage_mutex;
std::string g_stage = "starting";

void setStage(const std::string& s) {
  std::lock_guard lock(g_stage_mutex);
  g_stage = s;
}

void checkInterrupted() {
  if (g_interrupted) throw BenchError("interrupted", kInterrupted);
}

void sleepChecked(std::chrono::milliseconds d) {
  const auto until = Clock::now() + d;
  while (Clock::now() < until) {
    checkInterrupted();
    std::this_thread::sleep_for(std::min<Clock::duration>(20ms, until - Clock::now()));
  }
}

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string lastLines(const std::string& text, std::size_t n) {
  std::size_t pos = text.size();
  if (pos > 0 && text[pos - 1] == '\n') --pos;
  for (std::size_t i = 0; i < n; ++i) {
    if (pos == 0) return text;
    const std::size_t p = text.rfind('\n', pos - 1);
    if (p == std::string::npos) return text;
    pos = p;
  }
  return text.substr(pos + 1);
}

std::string selfDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

std::string findInPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(ss, dir, ':');) {
    const fs::path p = fs::path(dir.empty() ? "." : dir) / name;
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

// ---- the logger's memory ----------------------------------------------------------------

struct MemSample {
  long rss = -1;   // VmRSS [bytes]
  long anon = -1;  // RssAnon [bytes]: the heap, what the recorder's buffers are part of
  long hwm = -1;   // VmHWM [bytes]: the kernel's peak of VmRSS
};

// utime + stime of a process [s] from /proc/<pid>/stat; -1 if unreadable.
double cpuSecondsOf(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = stat.rfind(')');
  if (close == std::string::npos) return -1;
  std::istringstream fields(stat.substr(close + 2));  // from field 3, the state
  std::vector<std::string> f;
  for (std::string x; fields >> x && f.size() < 13;) f.push_back(x);
  if (f.size() < 13) return -1;
  return static_cast<double>(std::stoull(f[11]) + std::stoull(f[12])) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

double loadAverage() {
  std::ifstream in("/proc/loadavg");
  double l = -1;
  in >> l;
  return l;
}

MemSample memoryOf(pid_t pid) {
  MemSample m;
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    auto field = [&](const char* name, long& out) {
      if (line.rfind(name, 0) == 0) out = std::stol(line.substr(std::strlen(name))) * 1024;
    };
    field("VmRSS:", m.rss);
    field("RssAnon:", m.anon);
    field("VmHWM:", m.hwm);
  }
  return m;
}

// One thread of the logger, for telling where its time goes: CPU, waiting for a CPU (the run
// queue: the host is busy), or blocked in the kernel (state D: usually the disk).
struct ThreadStat {
  pid_t tid = 0;
  std::string name;
  std::uint64_t cpu_ns = 0, runqueue_ns = 0;            // /proc/<pid>/task/<tid>/schedstat, since the mark
  std::uint64_t samples = 0, running = 0, blocked = 0;  // states seen: any, R, D
};

// Samples a process's memory (and its threads' states) every 20 ms on its own thread until
// stopped.
class ProcessSampler {
 public:
  explicit ProcessSampler(pid_t pid) : pid_(pid), thread_([this] { run(); }) {}
  ~ProcessSampler() { stop(); }
  void stop() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  MemSample last() const {
    std::lock_guard lock(mutex_);
    return last_;
  }
  MemSample peak() const {
    std::lock_guard lock(mutex_);
    return peak_;
  }
  std::size_t samples() const {
    std::lock_guard lock(mutex_);
    return samples_;
  }
  // Starts the run's figures: the peak and the threads' counters from now.
  void mark() {
    std::lock_guard lock(mutex_);
    peak_ = last_;
    threads_.clear();
    for (const auto& [tid, sched] : schedstats())
      threads_[tid].cpu_ns = sched.first, threads_[tid].runqueue_ns = sched.second;
    marked_ = true;
  }
  // The threads' figures from mark() to now, busiest first.
  std::vector<ThreadStat> threads() const {
    std::map<pid_t, ThreadStat> t;
    {
      std::lock_guard lock(mutex_);
      t = threads_;
    }
    std::vector<ThreadStat> out;
    for (const auto& [tid, sched] : schedstats()) {
      ThreadStat s = t.count(tid) ? t[tid] : ThreadStat{};
      s.tid = tid;
      s.cpu_ns = sched.first >= s.cpu_ns ? sched.first - s.cpu_ns : 0;
      s.runqueue_ns = sched.second >= s.runqueue_ns ? sched.second - s.runqueue_ns : 0;
      if (s.name.empty()) s.name = threadName(tid);
      out.push_back(s);
    }
    std::sort(out.begin(), out.end(), [](const ThreadStat& a, const ThreadStat& b) { return a.cpu_ns > b.cpu_ns; });
    return out;
  }

 private:
  std::string taskPath(pid_t tid, const char* file) const {
    return "/proc/" + std::to_string(pid_) + "/task/" + std::to_string(tid) + "/" + file;
  }
  std::vector<pid_t> tids() const {
    std::vector<pid_t> out;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator("/proc/" + std::to_string(pid_) + "/task", ec)) {
      try {
        out.push_back(static_cast<pid_t>(std::stol(e.path().filename().string())));
      } catch (const std::exception&) {
      }
    }
    return out;
  }
  std::string threadName(pid_t tid) const {
    std::ifstream in(taskPath(tid, "comm"));
    std::string name;
    std::getline(in, name);
    return name;
  }
  // tid -> (ns on a CPU, ns waiting in the run queue)
  std::map<pid_t, std::pair<std::uint64_t, std::uint64_t>> schedstats() const {
    std::map<pid_t, std::pair<std::uint64_t, std::uint64_t>> out;
    for (pid_t tid : tids()) {
      std::ifstream in(taskPath(tid, "schedstat"));
      std::uint64_t cpu = 0, wait = 0;
      if (in >> cpu >> wait) out[tid] = {cpu, wait};
    }
    return out;
  }
  char threadState(pid_t tid) const {
    std::ifstream in(taskPath(tid, "stat"));
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto close = stat.rfind(')');
    return close != std::string::npos && close + 2 < stat.size() ? stat[close + 2] : '?';
  }
  void run() {
    std::unique_lock lock(mutex_);
    while (!stop_) {
      const bool marked = marked_;
      lock.unlock();
      const MemSample m = memoryOf(pid_);
      std::vector<std::pair<pid_t, char>> states;
      if (marked) {
        for (pid_t tid : tids()) states.emplace_back(tid, threadState(tid));
      }
      lock.lock();
      if (m.rss >= 0) {
        last_ = m;
        peak_.rss = std::max(peak_.rss, m.rss);
        peak_.anon = std::max(peak_.anon, m.anon);
        peak_.hwm = std::max(peak_.hwm, m.hwm);
        ++samples_;
      }
      for (const auto& [tid, st] : states) {
        ThreadStat& t = threads_[tid];
        if (t.name.empty()) t.name = threadName(tid);
        ++t.samples;
        if (st == 'R') ++t.running;
        if (st == 'D') ++t.blocked;
      }
      cv_.wait_for(lock, 20ms, [&] { return stop_; });
    }
  }
  pid_t pid_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  bool marked_ = false;
  MemSample last_, peak_;
  std::size_t samples_ = 0;
  std::map<pid_t, ThreadStat> threads_;
  std::thread thread_;
};

double mb(long bytes) { return bytes < 0 ? -1.0 : static_cast<double>(bytes) / kMB; }

// ---- dd ---------------------------------------------------------------------------------

struct DdResult {
  double mb_per_s = 0;
  std::uint64_t bytes = 0;
  double seconds = 0;
  std::string line;  // dd's summary line
};

// dd's sequential write speed in `dir`: `count` MiB of zeros, fdatasync'ed before dd exits.
DdResult measureDd(const fs::path& dir, int count_mib) {
  const std::string dd = findInPath("dd");
  if (dd.empty()) throw BenchError("dd not found in $PATH (needed for dd_mb_per_s; --dd-mb 0 skips it)");
  const fs::path target = dir / "dd.tmp";
  const fs::path log = dir / "dd.log";
  DdResult r;
  {
    ece::test::ChildProcess p(
        dd, {"if=/dev/zero", "of=" + target.string(), "bs=1M", "count=" + std::to_string(count_mib), "conv=fdatasync"},
        {"LC_ALL=C"}, log.string());
    const auto deadline = Clock::now() + 300s;
    while (!p.waitExit(50ms)) {
      if (g_interrupted || Clock::now() > deadline) {
        p.signal(SIGKILL);
        p.waitExit(5s);
        std::error_code ec;
        fs::remove(target, ec);
        if (g_interrupted) throw BenchError("interrupted", kInterrupted);
        throw BenchError("dd did not finish within 300 s (" + target.string() + ")");
      }
    }
    const std::string out = p.output();
    std::error_code ec;
    fs::remove(target, ec);
    fs::remove(log, ec);
    if (p.exitCode() != 0) {
      throw BenchError("dd exited " + std::to_string(p.exitCode().value_or(-1)) + ": " + lastLines(out, 5));
    }
    // "268435456 bytes (268 MB, 256 MiB) copied, 0.532 s, 505 MB/s"
    std::istringstream lines(out);
    for (std::string line; std::getline(lines, line);) {
      const auto copied = line.find(" copied, ");
      if (copied == std::string::npos) continue;
      r.line = line;
      r.bytes = std::stoull(line.substr(0, line.find(' ')));
      r.seconds = std::stod(line.substr(copied + 9));
    }
    if (r.line.empty() || r.seconds <= 0) throw BenchError("cannot read dd's speed from its output: " + out);
  }
  r.mb_per_s = static_cast<double>(r.bytes) / r.seconds / kMB;
  return r;
}

// ---- the streams ------------------------------------------------------------------------

struct Stream {
  std::string topic;
  bool cloud = false;
  double rate_hz = 0;
  std::uint64_t target = 0;  // samples to publish
  double phase = 0;          // of a period, so the streams do not all fire at once
  std::unique_ptr<bus::RawWriter> writer;

  std::atomic<std::uint64_t> published{0};  // samples 1..published were written
  std::atomic<std::uint64_t> bytes{0};      // CDR bytes written
  std::atomic<std::uint64_t> write_failures{0};
  std::atomic<bool> done{false};
  double max_late_ms = 0;  // the publishing thread's, read after join
  Clock::time_point last_write{};
  std::string error;  // why it stopped early
};

// Points of a plane 1.5 m in front of the camera with some noise: x, y, z, intensity.
msg::PointCloud makeCloud(std::size_t bytes, std::uint32_t seed) {
  msg::PointCloud c;
  const std::uint32_t step = 16;
  const std::uint32_t n = static_cast<std::uint32_t>(std::max<std::size_t>(1, bytes / step));
  c.header().frame_id("bench_camera");
  c.height(1);
  c.width(n);
  const char* names[] = {"x", "y", "z", "intensity"};
  for (std::uint32_t i = 0; i < 4; ++i) {
    msg::PointField f;
    f.name(names[i]);
    f.offset(4 * i);
    f.datatype(7);  // FLOAT32
    f.count(1);
    c.fields().push_back(f);
  }
  c.is_bigendian(false);
  c.point_step(step);
  c.row_step(step * n);
  c.is_dense(true);
  c.data().resize(std::size_t(step) * n);
  std::uint32_t s = seed * 2654435761u + 1;
  auto noise = [&] {
    s = s * 1664525u + 1013904223u;
    return (static_cast<float>(s >> 8) / 16777216.0f - 0.5f) * 0.004f;
  };
  const std::uint32_t side = std::max<std::uint32_t>(1, static_cast<std::uint32_t>(std::sqrt(double(n))));
  for (std::uint32_t i = 0; i < n; ++i) {
    const float p[4] = {0.001f * static_cast<float>(i % side) - 0.5f + noise(),
                        0.001f * static_cast<float>(i / side) - 0.5f + noise(), 1.5f + noise(),
                        100.0f + 1000.0f * noise()};
    std::memcpy(c.data().data() + std::size_t(i) * step, p, sizeof p);
  }
  return c;
}

void putSeq(std::uint8_t* p, std::uint64_t seq) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(seq >> (8 * i));
}
std::uint64_t getSeq(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= std::uint64_t(p[i]) << (8 * i);
  return v;
}

// One stream's publishing thread: sample k (1-based) is due at t0 + (phase + k - 1) / rate.
void publish(Stream& s, Clock::time_point t0, std::size_t small_bytes, std::size_t cloud_bytes,
             const std::atomic<bool>& stop) {
  std::vector<std::uint8_t> buf;
  msg::BenchPing ping;
  ping.payload(std::vector<std::uint8_t>(small_bytes, 0x5a));
  std::vector<msg::PointCloud> clouds;  // four different ones, as a camera's frames differ
  if (s.cloud) {
    for (std::uint32_t i = 0; i < 4; ++i) clouds.push_back(makeCloud(cloud_bytes, i));
  }
  const double period_s = 1.0 / s.rate_hz;
  int consecutive_failures = 0;
  for (std::uint64_t seq = 1; seq <= s.target && !stop;) {
    const auto due = t0 + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>((s.phase + static_cast<double>(seq - 1)) * period_s));
    std::this_thread::sleep_until(due);
    s.max_late_ms = std::max(s.max_late_ms, std::chrono::duration<double, std::milli>(Clock::now() - due).count());
    std::size_t n = 0;
    if (s.cloud) {
      msg::PointCloud& c = clouds[seq % clouds.size()];
      c.header().stamp(bus::timeNow());
      putSeq(c.data().data(), seq);
      n = bus::serializeInto(c, buf);
    } else {
      ping.sequence_number(seq);
      n = bus::serializeInto(ping, buf);
    }
    if (s.writer->write(buf.data(), n)) {
      s.last_write = Clock::now();
      s.bytes += n;
      s.published = seq;
      ++seq;
      consecutive_failures = 0;
    } else {
      ++s.write_failures;
      if (++consecutive_failures >= 5) {
        s.error = "the writer refused sample " + std::to_string(seq) +
                  " 5 times in a row (keep-all history full: the logger does not acknowledge)";
        break;
      }
    }
  }
  s.done = true;
}

// Stops and joins the publishing threads however the scope is left.
class StreamThreads {
 public:
  ~StreamThreads() { join(); }
  void start(std::function<void()> f) { threads_.emplace_back(std::move(f)); }
  void join() {
    stop = true;
    for (auto& t : threads_)
      if (t.joinable()) t.join();
  }
  std::atomic<bool> stop{false};

 private:
  std::vector<std::thread> threads_;
};

// ---- reading the file back --------------------------------------------------------------

struct StreamCheck {
  std::vector<std::uint8_t> seen;  // index = sequence number
  std::uint64_t written = 0;       // distinct sequence numbers in 1..published
  std::uint64_t duplicates = 0;
  std::uint64_t out_of_order = 0;
  std::uint64_t unexpected = 0;  // 0, above published, or not decodable
  std::uint64_t last = 0;
  std::string first_problem;
};

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;
};
Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * double(v.size() - 1) + 0.5))];
  };
  p.p50 = at(0.5);
  p.p99 = at(0.99);
  p.max = v.back();
  return p;
}

Json toJson(const Percentiles& p) { return Json{{"p50", p.p50}, {"p99", p.p99}, {"max", p.max}}; }

// The files of the logger's "writing /abs/path/x.mcap" log lines, in order.
std::vector<std::string> filesWritten(const std::string& log) {
  std::vector<std::string> files;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find(" writing /");
    if (at == std::string::npos) continue;
    std::string path = line.substr(at + 9);
    while (!path.empty() && (path.back() == '\r' || path.back() == ' ')) path.pop_back();
    if (path.size() > 5 && path.compare(path.size() - 5, 5, ".mcap") == 0) files.push_back(path);
  }
  return files;
}

// `from` moved to `to` (copied when rename cannot: another file system).
void moveFile(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (!ec) return;
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec) throw BenchError("cannot move " + from.string() + " to " + to.string() + ": " + ec.message());
  fs::remove(from, ec);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "logger_bench: publishers at rate and a real logger process; no-loss check, throughput vs dd, "
      "the logger's memory"};
  int publishers = 5;
  double rate_hz = 1000;
  double seconds = 30;
  std::string out;
  double cloud_hz = 0;
  std::size_t cloud_bytes = std::size_t(1) << 20;
  std::size_t small_bytes = 256;
  std::string logger_vendor = "fastdds";
  std::string vendor = kVendor;
  std::string logger_path;
  int domain = 53;
  std::vector<std::string> logger_sets;
  double discover_s = 0.2;
  int dd_mib = 256;
  double settle_s = 0.5;
  double drain_timeout_s = 0;
  double match_timeout_s = 20;
  double timeout_s = 0;
  app.add_option("--publishers", publishers, "small-message writers bench/logger/p0.. (BenchPing)")
      ->check(CLI::Range(0, 64));
  app.add_option("--rate", rate_hz, "samples per second of each small-message writer [Hz]")
      ->check(CLI::Range(0.01, 100000.0));
  app.add_option("--seconds", seconds, "how long to publish [s]")->check(CLI::Range(0.1, 86400.0));
  app.add_option("--out", out,
                 "where the logger's MCAP file goes (replaced if it exists); dd and the "
                 "logger's work folder use its folder")
      ->required();
  app.add_option("--cloud-hz", cloud_hz, "point clouds per second on bench/logger/cloud; 0: none")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--cloud-bytes", cloud_bytes, "bytes of point data per cloud (16 per point)")
      ->check(CLI::Range(std::size_t(16), std::size_t(64) << 20));
  app.add_option("--size", small_bytes, "payload bytes of each small message")
      ->check(CLI::Range(std::size_t(0), std::size_t(1) << 20));
  app.add_option("--logger-vendor", logger_vendor, "which logger binary: ece_logger_<vendor> (default fastdds)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--vendor", vendor,
                 "the publishers' DDS vendor (default: this binary's; runs logger_bench[_cyclonedds])")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--logger", logger_path, "the logger binary (default: ece_logger_<logger-vendor> next to this one)");
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--logger-set", logger_sets, "a logger config override key=value (repeatable), e.g. compression=lz4");
  app.add_option("--discover-s", discover_s, "the logger's discover_s")->check(CLI::Range(0.01, 10.0));
  app.add_option("--dd-mb", dd_mib, "MiB that dd writes for the reference speed; 0: skip dd")
      ->check(CLI::Range(0, 1 << 20));
  app.add_option("--settle", settle_s,
                 "seconds to wait after the last write before watching the logger's file for quiet")
      ->check(CLI::Range(0.0, 600.0));
  app.add_option("--drain-timeout", drain_timeout_s,
                 "most seconds to wait for the logger to write what it holds; default 60 + 2 x --seconds")
      ->check(CLI::Range(0.0, 864000.0));
  app.add_option("--match-timeout", match_timeout_s, "seconds to wait for the logger's readers to match")
      ->check(CLI::Range(1.0, 600.0));
  app.add_option("--timeout", timeout_s, "overall limit [s]; default 180 + 4 x --seconds + --drain-timeout")
      ->check(CLI::Range(0.0, 864000.0));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kBadArgs;
  }
  if (vendor != kVendor) {
    // The publishers' vendor is the linked bus backend: run the sibling binary.
    if (std::getenv("LOGGER_BENCH_REEXEC")) {
      std::cerr << "logger_bench: error: --vendor " << vendor << " but this binary publishes with " << kVendor << "\n";
      return kBadArgs;
    }
    const std::string other =
        selfDir() + "/" + (vendor == "fastdds" ? std::string("logger_bench") : "logger_bench_" + vendor);
    if (::access(other.c_str(), X_OK) != 0) {
      std::cerr << "logger_bench: error: --vendor " << vendor << " needs " << other << " (build it)\n";
      return kBadArgs;
    }
    ::setenv("LOGGER_BENCH_REEXEC", "1", 1);
    ::execv(other.c_str(), argv);
    std::cerr << "logger_bench: error: cannot run " << other << ": " << std::strerror(errno) << "\n";
    return kRunFailed;
  }
  if (publishers == 0 && cloud_hz <= 0) {
    std::cerr << "logger_bench: error: nothing to publish (--publishers 0 and no --cloud-hz)\n";
    return kBadArgs;
  }
  const std::uint64_t small_target = static_cast<std::uint64_t>(std::llround(rate_hz * seconds));
  const std::uint64_t cloud_target = static_cast<std::uint64_t>(std::llround(cloud_hz * seconds));
  if (publishers > 0 && small_target == 0) {
    std::cerr << "logger_bench: error: --rate x --seconds is less than one sample\n";
    return kBadArgs;
  }
  if (cloud_hz > 0 && cloud_target == 0) {
    std::cerr << "logger_bench: error: --cloud-hz x --seconds is less than one cloud\n";
    return kBadArgs;
  }
  for (const std::string& s : logger_sets) {
    if (s.find('=') == std::string::npos || s.front() == '=') {
      std::cerr << "logger_bench: error: --logger-set '" << s << "' is not key=value\n";
      return kBadArgs;
    }
    const std::string key = s.substr(0, s.find('='));
    if (key == "output_dir" || key == "prefix" || key == "discover_s") {
      std::cerr << "logger_bench: error: --logger-set " << key << " is the bench's (use --out / --discover-s)\n";
      return kBadArgs;
    }
  }
  if (logger_path.empty()) logger_path = selfDir() + "/ece_logger_" + logger_vendor;
  if (::access(logger_path.c_str(), X_OK) != 0) {
    std::cerr << "logger_bench: error: logger binary " << logger_path << " is missing or not executable"
              << " (build ece_logger_" << logger_vendor << ", or pass --logger PATH)\n";
    return kBadArgs;
  }
  const fs::path out_path = fs::absolute(out);
  const fs::path out_dir = out_path.parent_path();
  {
    std::error_code ec;
    if (!fs::is_directory(out_dir, ec)) {
      std::cerr << "logger_bench: error: --out: folder " << out_dir.string() << " does not exist\n";
      return kBadArgs;
    }
    if (fs::is_directory(out_path, ec)) {
      std::cerr << "logger_bench: error: --out " << out_path.string() << " is a folder\n";
      return kBadArgs;
    }
  }
  if (drain_timeout_s <= 0) drain_timeout_s = 60 + 2 * seconds;
  if (timeout_s <= 0) timeout_s = 180 + 4 * seconds + drain_timeout_s;
  // The logger flushes (and so grows its file) within flush_interval_s of writing a sample.
  double flush_interval_s = 1.0;
  for (const std::string& s : logger_sets) {
    if (s.rfind("flush_interval_s=", 0) == 0) {
      try {
        flush_interval_s = std::stod(s.substr(17));
      } catch (const std::exception&) {
        // the logger names the bad value
      }
    }
  }

  struct sigaction sa {};
  sa.sa_handler = [](int) { g_interrupted = true; };
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);

  // The overall limit: whatever hangs (the vendor, the logger, dd), the bench ends.
  std::mutex wd_mutex;
  std::condition_variable wd_cv;
  bool wd_done = false;
  std::thread watchdog([&] {
    std::unique_lock lock(wd_mutex);
    if (wd_cv.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return wd_done; })) return;
    std::string stage;
    {
      std::lock_guard s(g_stage_mutex);
      stage = g_stage;
    }
    std::cerr << "logger_bench: error: the overall --timeout of " << timeout_s << " s passed while " << stage
              << std::endl;
    if (const pid_t p = g_logger_pid.load(); p > 0) ::kill(p, SIGKILL);
    ::_exit(kTimedOut);
  });
  auto endWatchdog = [&] {
    {
      std::lock_guard lock(wd_mutex);
      wd_done = true;
    }
    wd_cv.notify_all();
    if (watchdog.joinable()) watchdog.join();
  };

  const fs::path work = out_dir / ("logger_bench_" + std::to_string(::getpid()) + ".work");
  bool keep_work = true;
  int rc = kOk;
  try {
    std::error_code ec;
    fs::create_directories(work, ec);
    if (ec) throw BenchError("cannot create the work folder " + work.string() + ": " + ec.message());

    // 1. The disk's sequential write speed, before anything else runs.
    DdResult dd;
    if (dd_mib > 0) {
      setStage("dd wrote " + std::to_string(dd_mib) + " MiB");
      std::cerr << "logger_bench: dd " << dd_mib << " MiB in " << out_dir.string() << " ..." << std::endl;
      dd = measureDd(work, dd_mib);
      std::cerr << "logger_bench: dd: " << dd.line << std::endl;
    }

    // 2. The logger.
    setStage("the logger started");
    std::vector<std::string> largs{"--domain", std::to_string(domain), "--set", "output_dir=" + work.string(),
                                   "--set",    "prefix=logger_bench",  "--set", "discover_s=" + num(discover_s),
                                   // No live view unless asked (--logger-set live_port=N): benches in
                                   // parallel would compete for the port.
                                   "--set",    "live_port=0"};
    for (const std::string& s : logger_sets) largs.insert(largs.end(), {"--set", s});
    const std::string log_path = (work / "logger.log").string();
    auto logger = std::make_unique<ece::test::ChildProcess>(logger_path, largs, std::vector<std::string>{}, log_path);
    if (!logger->started()) throw BenchError("cannot start " + logger_path);
    g_logger_pid = logger->pid();
    auto loggerFailed = [&](const std::string& what) {
      return BenchError(what + "; the logger's log (" + log_path + "), last lines:\n" +
                        lastLines(logger->output(), 20));
    };
    auto checkLoggerRunning = [&] {
      if (logger->waitExit(0ms)) {
        throw loggerFailed(logger_path + " exited early with code " + std::to_string(logger->exitCode().value_or(-1)));
      }
    };
    ProcessSampler memory(logger->pid());
    {
      const auto deadline = Clock::now() + 20s;
      while (filesWritten(logger->output()).empty()) {
        checkInterrupted();
        checkLoggerRunning();
        if (Clock::now() > deadline) throw loggerFailed("the logger did not log 'writing <file>' within 20 s");
        std::this_thread::sleep_for(50ms);
      }
    }
    std::cerr << "logger_bench: logger " << logger_path << " (pid " << logger->pid() << ") writing into "
              << work.string() << std::endl;

    // 3. The writers, matched with the logger's readers before the first sample.
    setStage("the writers waited for the logger's readers");
    bus::ParticipantOptions po;
    po.domain_id = domain;
    po.name = "logger_bench";
    std::shared_ptr<bus::Participant> participant = bus::createParticipant(po);
    const bus::Qos qos{bus::Reliability::kReliable, bus::Durability::kVolatile, bus::History::kKeepAll, 1};
    std::vector<std::unique_ptr<Stream>> streams;
    const int n_streams = publishers + (cloud_hz > 0 ? 1 : 0);
    for (int i = 0; i < n_streams; ++i) {
      auto s = std::make_unique<Stream>();
      s->cloud = i == publishers;
      s->topic = s->cloud ? "bench/logger/cloud" : "bench/logger/p" + std::to_string(i);
      s->rate_hz = s->cloud ? cloud_hz : rate_hz;
      s->target = s->cloud ? cloud_target : small_target;
      s->phase = static_cast<double>(i) / n_streams;
      s->writer = participant->createWriter(s->topic, s->cloud ? kCloudType : kSmallType, qos);
      streams.push_back(std::move(s));
    }
    {
      const auto deadline = Clock::now() + std::chrono::duration<double>(match_timeout_s);
      for (;;) {
        std::string unmatched;
        for (const auto& s : streams)
          if (s->writer->matchedReaders() < 1) unmatched += (unmatched.empty() ? "" : ", ") + s->topic;
        if (unmatched.empty()) break;
        checkInterrupted();
        checkLoggerRunning();
        if (Clock::now() > deadline) {
          throw loggerFailed("no reader of the logger matched " + unmatched + " within " + num(match_timeout_s) +
                             " s (domain " + std::to_string(domain) + ")");
        }
        std::this_thread::sleep_for(20ms);
      }
    }
    // The writer has matched the reader; give the reader's side of the match a moment too
    // (the logger creates its reader after discovering our writer, so it normally is first).
    sleepChecked(500ms);
    checkLoggerRunning();
    const MemSample start_mem = memory.last();
    memory.mark();
    const double cpu_start = cpuSecondsOf(logger->pid());
    const double load_start = loadAverage();
    struct rusage ru_start {};
    ::getrusage(RUSAGE_SELF, &ru_start);

    setStage("publishing");
    std::cerr << "logger_bench: publishing " << publishers << " x " << rate_hz << " Hz"
              << (cloud_hz > 0 ? " + " + std::to_string(cloud_bytes) + " B clouds at " + num(cloud_hz) + " Hz"
                               : std::string())
              << " for " << seconds << " s (" << kVendor << " -> logger " << logger_vendor << ", domain " << domain
              << ")" << std::endl;
    StreamThreads threads;
    const Clock::time_point t0 = Clock::now() + 20ms;
    const std::int64_t t0_wall_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count() +
        20'000'000;
    for (auto& s : streams) {
      Stream* sp = s.get();
      threads.start(
          [sp, t0, small_bytes, cloud_bytes, &threads] { publish(*sp, t0, small_bytes, cloud_bytes, threads.stop); });
    }
    MemSample mid_mem;
    bool mid_taken = false;
    auto next_report = t0 + 1s;
    double last_cpu = cpu_start;
    for (;;) {
      bool all_done = true;
      for (const auto& s : streams) all_done = all_done && s->done;
      if (all_done) break;
      if (g_interrupted) {
        threads.join();
        throw BenchError("interrupted", kInterrupted);
      }
      if (logger->waitExit(0ms)) {
        threads.join();
        checkLoggerRunning();
      }
      const auto now = Clock::now();
      if (!mid_taken &&
          now >= t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds / 2))) {
        mid_mem = memory.last();
        mid_taken = true;
      }
      if (now >= next_report) {
        std::uint64_t n = 0, failures = 0;
        for (const auto& s : streams) n += s->published, failures += s->write_failures;
        const MemSample m = memory.last();
        const double cpu = cpuSecondsOf(logger->pid());
        char line[256];
        std::snprintf(
            line, sizeof line,
            "logger_bench: %5.1f / %.1f s  published %llu  write failures %llu  logger rss %.1f MB (anon %.1f, "
            "peak %.1f), cpu %.0f%%  load %.1f",
            std::chrono::duration<double>(now - t0).count(), seconds, static_cast<unsigned long long>(n),
            static_cast<unsigned long long>(failures), mb(m.rss), mb(m.anon), mb(memory.peak().rss),
            100.0 * (cpu - last_cpu), loadAverage());
        last_cpu = cpu;
        std::cerr << line << std::endl;
        next_report += 1s;
      }
      std::this_thread::sleep_for(10ms);
    }
    threads.join();
    const MemSample end_mem = memory.last();
    Clock::time_point last_write = t0;
    std::string stream_errors;
    for (const auto& s : streams) {
      last_write = std::max(last_write, s->last_write);
      if (!s->error.empty()) stream_errors += (stream_errors.empty() ? "" : "; ") + s->topic + ": " + s->error;
    }
    const double publish_s = std::max(1e-9, std::chrono::duration<double>(last_write - t0).count());

    // 4. Wait until the logger has written what it holds (its readers' queues, what the
    // writers still hold unacknowledged), stop it, take its file. The logger flushes within
    // flush_interval_s of writing a sample, and the file on disk can be read up to its last
    // complete chunk; so once the file grows by less than 64 KiB over flush_interval_s +
    // 0.5 s (its own 1 Hz heartbeat is recorded too), its per-topic message counts are read
    // (ece::mcap::Reader scans a file that has no summary yet). Done when every writer's
    // samples are there, or when two such reads, a quiet window apart, find no progress (the
    // rest is lost, not late), or at --drain-timeout.
    setStage("waiting for the logger to write what it holds");
    std::cerr << "logger_bench: published; waiting for the logger to write everything" << std::endl;
    sleepChecked(std::chrono::milliseconds(static_cast<long>(settle_s * 1000)));
    auto mcapFiles = [&] {
      std::vector<fs::path> found;
      std::error_code dir_ec;
      for (const auto& e : fs::directory_iterator(work, dir_ec))
        if (e.path().extension() == ".mcap") found.push_back(e.path());
      return found;
    };
    auto mcapBytes = [&] {
      std::uint64_t total = 0;
      for (const fs::path& f : mcapFiles()) {
        std::error_code size_ec;
        const auto n = fs::file_size(f, size_ec);
        if (!size_ec) total += n;
      }
      return total;
    };
    // Messages per bench topic in the files as they are on disk now.
    auto countsOnDisk = [&] {
      std::map<std::string, std::uint64_t> counts;
      for (const fs::path& f : mcapFiles()) {
        auto r = ece::mcap::Reader::open(f.string());
        if (!r || !r->statistics()) continue;
        for (const auto& [id, n] : r->statistics()->channel_message_counts) {
          if (const auto c = r->channels().find(id); c != r->channels().end()) counts[c->second.topic] += n;
        }
      }
      return counts;
    };
    constexpr std::uint64_t kQuietBytes = 64 * 1024;
    const auto window =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(flush_interval_s + 0.5));
    const auto drain_deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(drain_timeout_s));
    std::vector<std::pair<Clock::time_point, std::uint64_t>> sizes;
    std::optional<std::map<std::string, std::uint64_t>> last_counts;
    std::string drain_result = "timeout";
    std::uint64_t on_disk = 0;
    int scans = 0;
    auto next_drain_report = Clock::now() + 1s;
    for (;;) {
      checkInterrupted();
      checkLoggerRunning();
      const auto now = Clock::now();
      const std::uint64_t size = mcapBytes();
      sizes.emplace_back(now, size);
      std::size_t oldest = 0;  // the newest sample at least a window old
      while (oldest + 1 < sizes.size() && now - sizes[oldest + 1].first >= window) ++oldest;
      sizes.erase(sizes.begin(), sizes.begin() + static_cast<std::ptrdiff_t>(oldest));
      if (now - sizes.front().first >= window && size - sizes.front().second < kQuietBytes) {
        const auto counts = countsOnDisk();
        ++scans;
        bool complete = true;
        on_disk = 0;
        for (const auto& st : streams) {
          const auto it = counts.find(st->topic);
          const std::uint64_t n = it == counts.end() ? 0 : it->second;
          on_disk += std::min<std::uint64_t>(n, st->published);
          complete = complete && n >= st->published;
        }
        if (complete) {
          drain_result = "complete";
          break;
        }
        if (last_counts && *last_counts == counts) {
          drain_result = "no progress";
          break;
        }
        last_counts = counts;
        sizes.clear();  // the next read a whole quiet window later
      }
      if (now > drain_deadline) break;
      if (now >= next_drain_report) {
        const MemSample m = memory.last();
        char line[240];
        std::snprintf(
            line, sizeof line, "logger_bench: %5.1f s after the last write: logger file %.1f MB%s, rss %.1f MB",
            std::chrono::duration<double>(now - last_write).count(), static_cast<double>(size) / kMB,
            scans > 0 ? (", " + std::to_string(on_disk) + " bench samples on disk at the last read").c_str() : "",
            mb(m.rss));
        std::cerr << line << std::endl;
        next_drain_report += 1s;
      }
      std::this_thread::sleep_for(100ms);
    }
    const double waited_s = secondsSince(last_write);
    if (drain_result != "complete") {
      std::cerr << "logger_bench: the logger's file does not hold every sample " << waited_s
                << " s after the last write (" << drain_result << "); stopping it anyway" << std::endl;
    }
    const double cpu_end = cpuSecondsOf(logger->pid());
    const std::vector<ThreadStat> logger_threads = memory.threads();
    const double load_end = loadAverage();
    struct rusage ru_end {};
    ::getrusage(RUSAGE_SELF, &ru_end);
    const double run_wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    auto tv = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
    const double bench_cpu_s =
        tv(ru_end.ru_utime) + tv(ru_end.ru_stime) - tv(ru_start.ru_utime) - tv(ru_start.ru_stime);
    const MemSample before_stop = memoryOf(logger->pid());
    setStage("the logger closed its file after SIGTERM");
    const auto stop_at = Clock::now();
    logger->signal(SIGTERM);
    if (!logger->waitExit(60s)) {
      logger->signal(SIGKILL);
      logger->waitExit(5s);
      throw loggerFailed("the logger did not exit within 60 s of SIGTERM (killed)");
    }
    const double close_s = secondsSince(stop_at);
    g_logger_pid = -1;
    memory.stop();
    const std::string log = logger->output();
    if (logger->exitCode() != 0) {
      throw loggerFailed("the logger exited " + std::to_string(logger->exitCode().value_or(-1)) + " after SIGTERM");
    }
    for (auto& s : streams) s->writer.reset();
    participant.reset();

    const std::vector<std::string> written_files = filesWritten(log);
    if (written_files.empty()) throw loggerFailed("the logger's log names no file it wrote");
    std::vector<fs::path> files;
    for (std::size_t i = 0; i < written_files.size(); ++i) {
      fs::path to = out_path;
      if (i > 0)
        to.replace_filename(out_path.stem().string() + "_" + std::to_string(i) + out_path.extension().string());
      if (!fs::exists(written_files[i]))
        throw loggerFailed("the file the logger named is not there: " + written_files[i]);
      moveFile(written_files[i], to);
      files.push_back(to);
    }

    // 5. Read it back.
    setStage("reading the file back");
    std::cerr << "logger_bench: reading " << out_path.string() << (files.size() > 1 ? " (and its rotated files)" : "")
              << " back" << std::endl;
    std::map<std::string, std::size_t> index;
    std::vector<StreamCheck> checks(streams.size());
    for (std::size_t i = 0; i < streams.size(); ++i) {
      index[streams[i]->topic] = i;
      checks[i].seen.assign(streams[i]->published + 1, 0);
    }
    std::vector<double> delay_small, delay_cloud;
    // The logger's lag over the run: the largest receive delay of the samples written in
    // each interval of the publishing time (at most 60 intervals).
    const double lag_bucket_s = std::max(1.0, std::ceil(publish_s / 60.0));
    std::vector<double> lag_ms(static_cast<std::size_t>(std::ceil(publish_s / lag_bucket_s)) + 1, 0.0);
    std::uint64_t file_bytes = 0, chunks = 0, max_chunk = 0, largest = 0, other_messages = 0;
    std::string compression;
    for (const fs::path& f : files) {
      file_bytes += fs::file_size(f);
      auto reader = ece::mcap::Reader::open(f.string());
      if (!reader) throw BenchError("cannot read the logger's file: " + reader.error());
      if (reader->truncated()) throw BenchError(f.string() + " is truncated (the logger did not close it)");
      chunks = reader->chunkIndexes().size();  // of the last file: what the writer held at the end
      for (const auto& c : reader->chunkIndexes()) {
        max_chunk = std::max(max_chunk, c.uncompressed_size);
        if (compression.empty()) compression = c.compression.empty() ? "none" : c.compression;
      }
      const ece::Status s = reader->forEachMessage([&](const ece::mcap::Channel& ch, const ece::mcap::Message& m) {
        largest = std::max<std::uint64_t>(largest, m.data.size());
        const auto it = index.find(ch.topic);
        if (it == index.end()) {
          ++other_messages;
          return;
        }
        const Stream& st = *streams[it->second];
        StreamCheck& c = checks[it->second];
        const double delay_ms = (static_cast<double>(m.log_time) - static_cast<double>(m.publish_time)) / 1e6;
        const double at_s = (static_cast<double>(m.publish_time) - static_cast<double>(t0_wall_ns)) / 1e9;
        const std::size_t bucket =
            std::min(lag_ms.size() - 1, static_cast<std::size_t>(std::max(0.0, at_s / lag_bucket_s)));
        lag_ms[bucket] = std::max(lag_ms[bucket], delay_ms);
        std::uint64_t seq = 0;
        std::string err;
        if (st.cloud) {
          msg::PointCloud cloud;
          err = bus::fromCdr(m.data.data(), m.data.size(), cloud);
          if (err.empty() && cloud.data().size() < 8)
            err = "a cloud of " + std::to_string(cloud.data().size()) + " bytes";
          if (err.empty()) seq = getSeq(cloud.data().data());
          delay_cloud.push_back(delay_ms);
        } else {
          msg::BenchPing ping;
          err = bus::fromCdr(m.data.data(), m.data.size(), ping);
          seq = ping.sequence_number();
          delay_small.push_back(delay_ms);
        }
        if (!err.empty() || seq == 0 || seq > st.published.load()) {
          ++c.unexpected;
          if (c.first_problem.empty()) {
            c.first_problem = !err.empty() ? "message " + std::to_string(m.sequence) + " does not decode: " + err
                                           : "sequence number " + std::to_string(seq) + " was never published";
          }
          return;
        }
        if (c.seen[seq]) {
          ++c.duplicates;
          if (c.first_problem.empty()) c.first_problem = "sequence number " + std::to_string(seq) + " twice";
        } else {
          c.seen[seq] = 1;
          ++c.written;
        }
        if (seq < c.last) {
          ++c.out_of_order;
          if (c.first_problem.empty()) {
            c.first_problem = "sequence number " + std::to_string(seq) + " after " + std::to_string(c.last);
          }
        }
        c.last = std::max(c.last, seq);
      });
      if (!s) throw BenchError("reading " + f.string() + ": " + s.error());
    }

    // The report.
    std::uint64_t published = 0, written = 0, duplicates = 0, out_of_order = 0, unexpected = 0, failures = 0;
    std::uint64_t payload_bytes = 0, lost_at_end = 0;
    double behind_ms = 0;
    Json per_writer = Json::array();
    for (std::size_t i = 0; i < streams.size(); ++i) {
      const Stream& s = *streams[i];
      const StreamCheck& c = checks[i];
      const std::uint64_t p = s.published;
      std::optional<std::uint64_t> first_missing;
      std::uint64_t missing_at_end = 0;
      for (std::uint64_t q = 1; q <= p; ++q) {
        if (c.seen[q]) continue;
        if (!first_missing) first_missing = q;
        if (q > c.last) ++missing_at_end;
      }
      Json w{{"topic", s.topic},
             {"type", s.cloud ? kCloudType : kSmallType},
             {"rate_hz", s.rate_hz},
             {"target", s.target},
             {"published", p},
             {"written", c.written},
             {"lost", p - c.written},
             {"duplicates", c.duplicates},
             {"out_of_order", c.out_of_order},
             {"unexpected", c.unexpected},
             {"write_failures", s.write_failures.load()},
             {"behind_max_ms", s.max_late_ms}};
      if (first_missing) {
        w["first_missing"] = *first_missing;
        w["missing_at_end"] = missing_at_end;
      }
      lost_at_end += missing_at_end;
      if (!c.first_problem.empty()) w["first_problem"] = c.first_problem;
      if (!s.error.empty()) w["error"] = s.error;
      per_writer.push_back(w);
      published += p;
      written += c.written;
      duplicates += c.duplicates;
      out_of_order += c.out_of_order;
      unexpected += c.unexpected;
      failures += s.write_failures;
      payload_bytes += s.bytes;
      behind_ms = std::max(behind_ms, s.max_late_ms);
    }
    std::uint64_t target = 0;
    for (const auto& s : streams) target += s->target;
    const double mb_per_s = static_cast<double>(payload_bytes) / publish_s / kMB;
    const double disk_mb_per_s = static_cast<double>(file_bytes) / publish_s / kMB;
    const double bound = 2.0 * static_cast<double>(max_chunk) + 65536.0 + 150.0 * static_cast<double>(chunks);
    const MemSample peak = memory.peak();
    const long rss_peak = std::max(peak.rss, before_stop.hwm);
    const bool ok = written == published && published == target && duplicates == 0 && out_of_order == 0 &&
                    unexpected == 0 && stream_errors.empty();
    Json j;
    j["published"] = published;
    j["written"] = written;
    j["lost"] = published - written;
    j["mb_per_s"] = mb_per_s;
    j["disk_mb_per_s"] = disk_mb_per_s;
    if (dd_mib > 0) {
      j["dd_mb_per_s"] = dd.mb_per_s;
      j["disk_vs_dd"] = disk_mb_per_s / dd.mb_per_s;
      j["payload_vs_dd"] = mb_per_s / dd.mb_per_s;
    }
    j["logger_rss_peak_mb"] = mb(rss_peak);
    j["logger_rss_start_mb"] = mb(start_mem.rss);
    j["logger_rss_mid_mb"] = mb(mid_mem.rss);
    j["logger_rss_end_mb"] = mb(end_mem.rss);
    j["logger_rss_growth_mb"] = mb(rss_peak - start_mem.rss);
    j["logger_anon_start_mb"] = mb(start_mem.anon);
    j["logger_anon_peak_mb"] = mb(peak.anon);
    j["logger_anon_growth_mb"] = mb(peak.anon - start_mem.anon);
    j["recorder_bound_mb"] = bound / kMB;
    j["drain"] = drain_result;  // complete | no progress | timeout
    j["waited_after_publish_s"] = waited_s;
    j["logger_cpu_pct"] = 100.0 * (cpu_end - cpu_start) / run_wall_s;
    j["bench_cpu_pct"] = 100.0 * bench_cpu_s / run_wall_s;
    j["loadavg_1m"] = {{"start", load_start}, {"end", load_end}};
    j["cpus"] = std::thread::hardware_concurrency();
    // The logger's busiest threads over the run: on a CPU, waiting for one, blocked (D).
    Json busiest = Json::array();
    for (const ThreadStat& t : logger_threads) {
      if (busiest.size() >= 4 || t.cpu_ns < 50'000'000) break;
      const double n = static_cast<double>(std::max<std::uint64_t>(1, t.samples));
      busiest.push_back({{"tid", t.tid},
                         {"name", t.tid == logger->pid() ? "main" : t.name},
                         {"cpu_pct", 100.0 * static_cast<double>(t.cpu_ns) / 1e9 / run_wall_s},
                         {"runqueue_pct", 100.0 * static_cast<double>(t.runqueue_ns) / 1e9 / run_wall_s},
                         {"running_pct", 100.0 * static_cast<double>(t.running) / n},
                         {"blocked_pct", 100.0 * static_cast<double>(t.blocked) / n}});
    }
    j["logger_threads"] = busiest;
    j["ok"] = ok;
    j["lost_at_end"] = lost_at_end;  // after the last sequence number that arrived, per writer
    j["target"] = target;
    j["duplicates"] = duplicates;
    j["out_of_order"] = out_of_order;
    j["unexpected"] = unexpected;
    j["write_failures"] = failures;
    j["publish_s"] = publish_s;
    j["behind_max_ms"] = behind_ms;
    j["delay_ms"] = {{"small", toJson(percentiles(delay_small))}, {"cloud", toJson(percentiles(delay_cloud))}};
    for (double& v : lag_ms) v = std::round(v * 10) / 10;
    j["lag_ms"] = {{"every_s", lag_bucket_s}, {"max", lag_ms}};
    j["payload_mb"] = static_cast<double>(payload_bytes) / kMB;
    j["file_mb"] = static_cast<double>(file_bytes) / kMB;
    j["files"] = files.size();
    j["chunks"] = chunks;
    j["max_chunk_mb"] = static_cast<double>(max_chunk) / kMB;
    j["largest_message_bytes"] = largest;
    j["compression"] = compression;
    j["other_messages"] = other_messages;
    j["logger_close_s"] = close_s;
    j["memory_samples"] = memory.samples();
    if (dd_mib > 0) j["dd"] = {{"bytes", dd.bytes}, {"seconds", dd.seconds}, {"line", dd.line}};
    j["config"] = {{"publishers", publishers},
                   {"rate_hz", rate_hz},
                   {"seconds", seconds},
                   {"size", small_bytes},
                   {"cloud_hz", cloud_hz},
                   {"cloud_bytes", cloud_bytes},
                   {"vendor", kVendor},
                   {"logger_vendor", logger_vendor},
                   {"logger", logger_path},
                   {"logger_set", logger_sets},
                   {"domain", domain},
                   {"settle_s", settle_s},
                   {"drain_timeout_s", drain_timeout_s},
                   {"flush_interval_s", flush_interval_s},
                   {"out", out_path.string()}};
    if (!stream_errors.empty()) j["error"] = stream_errors;
    j["per_writer"] = per_writer;
    std::cout << j.dump() << std::endl;
    if (!ok) {
      std::cerr << "logger_bench: FAILED: published " << published << " of " << target << ", written " << written
                << ", lost " << published - written << ", duplicates " << duplicates << ", out of order "
                << out_of_order << ", unexpected " << unexpected << (stream_errors.empty() ? "" : "; " + stream_errors)
                << "\n"
                << "logger_bench: the logger's log: " << log_path << std::endl;
      rc = kCheckFailed;
    } else {
      keep_work = false;
    }
  } catch (const BenchError& e) {
    std::cerr << "logger_bench: error: " << e.what() << std::endl;
    if (fs::exists(work)) std::cerr << "logger_bench: work folder kept: " << work.string() << std::endl;
    rc = e.code;
  } catch (const std::exception& e) {
    std::cerr << "logger_bench: error: " << e.what() << std::endl;
    if (fs::exists(work)) std::cerr << "logger_bench: work folder kept: " << work.string() << std::endl;
    rc = kRunFailed;
  }
  if (!keep_work) {
    std::error_code ec;
    fs::remove_all(work, ec);
  }
  endWatchdog();
  return rc;
}
