// Fuzzing the PCD loader: parsePcd (parsePcdHeader, readPcdAscii, and PCL's binary reader
// behind them) on arbitrary bytes. A bad input must come back as a failed Result: a crash,
// an exception, an accepted cloud whose size does not match its WIDTH * HEIGHT, or a header
// that passed the checks but that PCL reads differently is a bug.
//
// Two builds of this file (services/perception/CMakeLists.txt):
//  - pcd_fuzz_libfuzzer (-DECE_FUZZ=ON with clang, -fsanitize=fuzzer,address):
//    LLVMFuzzerTestOneInput only, for coverage-guided runs of any length.
//  - pcd_fuzz (always, CTest label fuzz): main() below runs a seeded, bounded mutation loop
//    (bit flips, truncation, header-number edits, inserted garbage, binary_compressed size
//    edits) over seed files: the bad cases of the tests, small good files and real PCD
//    headers cut short. Every 64th input also goes through loadPcd from a file, which must
//    agree with parsePcd and throw nothing but ece::Error. An input slower than 1 s fails
//    too (an allocation proportional to a claim). A failing input is written to
//    pcd_fuzz_failure.pcd in the working folder. --write-seeds DIR writes the seeds as a
//    corpus for the libFuzzer build.
#include "services/perception/detector.hpp"
#include "services/perception/pcd_header.hpp"
#include "services/perception/test/pcd_test_files.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

namespace {

// What is wrong with how parsePcd handled `bytes`, empty when nothing is; `refusal` gets
// its error (empty when it accepted the bytes).
std::string bugIn(std::string_view bytes, std::string* refusal = nullptr) {
  try {
    const ece::Result<ece::PointCloud> r = ece::perception::parsePcd(bytes);
    if (refusal) *refusal = r ? "" : r.error();
    if (!r && r.error().rfind("PCL reads the header differently", 0) == 0) return r.error();  // checks and PCL disagree
    if (r && r->points.size() != std::size_t(r->width) * r->height)
      return "accepted a cloud of " + std::to_string(r->points.size()) + " points as " + std::to_string(r->width) +
             " x " + std::to_string(r->height);
  } catch (const std::exception& e) {
    return std::string("parsePcd threw: ") + e.what();
  } catch (...) {
    return "parsePcd threw a non-std exception";
  }
  return "";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bug = bugIn(std::string_view(reinterpret_cast<const char*>(data), size));
  if (!bug.empty()) {
    std::fprintf(stderr, "pcd_fuzz: %s\n", bug.c_str());
    std::abort();  // libFuzzer keeps the input as a crash
  }
  return 0;
}

#ifndef ECE_LIBFUZZER

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <vector>

#include <unistd.h>

namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  std::uint64_t iterations = 20000;
  double seconds = 20;
  std::uint64_t seed = 1;
  std::vector<std::string> seed_files;
  std::string write_seeds;  // a folder: write the seeds there (a libFuzzer corpus) and stop
};

// Where the header of `s` ends (after its DATA line), or a guess for bytes without one.
std::size_t headerEnd(const std::string& s) {
  const std::size_t data = s.find("\nDATA ");
  const std::size_t nl = data == std::string::npos ? std::string::npos : s.find('\n', data + 1);
  return nl == std::string::npos ? std::min<std::size_t>(s.size(), 256) : nl + 1;
}

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  std::string mutate(std::string s) {
    const int n = 1 + int(below(3));
    for (int i = 0; i < n; ++i) {
      switch (below(6)) {
        case 0: flipBit(s); break;
        case 1:
          if (!s.empty()) s.resize(below(s.size()));
          break;
        case 2: editNumber(s); break;
        case 3: insertGarbage(s); break;
        case 4: editCompressedSizes(s); break;
        default: editLine(s);
      }
    }
    return s;
  }

 private:
  std::uint64_t below(std::uint64_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<std::uint64_t>(0, n - 1)(rng_);
  }

  // Half the flips land in the header, where one bit changes what PCL would allocate.
  std::size_t position(const std::string& s) {
    return below(2) ? below(std::min(s.size(), headerEnd(s) + 16)) : below(s.size());
  }

  void flipBit(std::string& s) {
    if (s.empty()) return;
    s[position(s)] ^= char(1 << below(8));
  }

  std::string interestingNumber() {
    static const char* const kNumbers[] = {"0",
                                           "1",
                                           "2",
                                           "3",
                                           "7",
                                           "-1",
                                           "255",
                                           "65536",
                                           "2147483647",
                                           "2147483648",
                                           "4294967295",
                                           "4294967296",
                                           "50000000",
                                           "50000001",
                                           "1000000000",
                                           "9223372036854775808",
                                           "18446744073709551615",
                                           "18446744073709551616",
                                           "1e9",
                                           "nan",
                                           "4.5",
                                           "+3",
                                           ""};
    if (below(4) == 0) return std::to_string(below(1000000));
    return kNumbers[below(std::size(kNumbers))];
  }

  // Replaces one run of digits in the header (a WIDTH, SIZE, COUNT, POINTS ...).
  void editNumber(std::string& s) {
    const std::size_t end = headerEnd(s);
    std::vector<std::pair<std::size_t, std::size_t>> runs;
    for (std::size_t i = 0; i < end;) {
      if (s[i] >= '0' && s[i] <= '9') {
        std::size_t j = i;
        while (j < end && s[j] >= '0' && s[j] <= '9') ++j;
        runs.emplace_back(i, j - i);
        i = j;
      } else {
        ++i;
      }
    }
    if (runs.empty()) return;
    const auto [at, len] = runs[below(runs.size())];
    s.replace(at, len, interestingNumber());
  }

  void insertGarbage(std::string& s) {
    static const std::string kPieces[] = {" ",
                                          "\n",
                                          "\r\n",
                                          "\t",
                                          "#",
                                          "x",
                                          "nan",
                                          "-",
                                          "1e400",
                                          "DATA ascii\n",
                                          "FIELDS x y z\n",
                                          std::string(1, '\0'),
                                          "\xff"};
    std::string g;
    const std::size_t n = 1 + below(4);
    for (std::size_t i = 0; i < n; ++i)
      g += below(3) ? kPieces[below(std::size(kPieces))] : std::string(1, char(below(256)));
    s.insert(position(s) + (s.empty() ? 0 : below(2)), g);
  }

  // The two uint32 after a binary_compressed header: compressed and raw size.
  void editCompressedSizes(std::string& s) {
    const std::size_t at = s.find("DATA binary_compressed\n");
    if (at == std::string::npos) return flipBit(s);
    const std::size_t body = at + 23 + 4 * below(2);
    if (body + 4 > s.size()) return;
    const std::uint32_t values[] = {0,
                                    1,
                                    8,
                                    36,
                                    88,
                                    std::uint32_t(s.size()),
                                    std::uint32_t(s.size() - body),
                                    0x7fffffff,
                                    0xffffffff,
                                    std::uint32_t(below(1u << 20))};
    const std::uint32_t v = values[below(std::size(values))];
    std::memcpy(&s[body], &v, 4);
  }

  // Deletes or repeats one header line.
  void editLine(std::string& s) {
    const std::size_t end = headerEnd(s);
    std::vector<std::size_t> starts{0};
    for (std::size_t i = 0; i + 1 < end; ++i)
      if (s[i] == '\n') starts.push_back(i + 1);
    const std::size_t k = below(starts.size());
    const std::size_t from = starts[k];
    const std::size_t to = k + 1 < starts.size() ? starts[k + 1] : end;
    const std::string line = s.substr(from, to - from);
    if (below(2)) {
      s.erase(from, to - from);
    } else {
      s.insert(from, line);
    }
  }

  std::mt19937_64 rng_;
};

bool sameCloud(const ece::PointCloud& a, const ece::PointCloud& b) {
  if (a.width != b.width || a.height != b.height || a.frame_id != b.frame_id || a.points.size() != b.points.size())
    return false;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const bool fa = a.points[i].allFinite(), fb = b.points[i].allFinite();
    if (fa != fb || (fa && a.points[i] != b.points[i])) return false;
  }
  return true;
}

// loadPcd on the bytes in a file against parsePcd on the same bytes.
std::string fileBug(const std::string& bytes, const std::string& path) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  const ece::Result<ece::PointCloud> expected = ece::perception::parsePcd(bytes);
  try {
    const ece::PointCloud c = ece::perception::loadPcd(path);
    if (!expected) return "loadPcd accepted what parsePcd refused (" + expected.error() + ")";
    if (!sameCloud(c, *expected)) return "loadPcd and parsePcd read different clouds";
  } catch (const ece::Error& e) {
    if (expected) return std::string("loadPcd refused what parsePcd accepted: ") + e.what();
    if (e.what() != path + ": " + expected.error())
      return std::string("loadPcd said '") + e.what() + "', parsePcd '" + expected.error() + "'";
  } catch (const std::exception& e) {
    return std::string("loadPcd threw something else than ece::Error: ") + e.what();
  } catch (...) {
    return "loadPcd threw a non-std exception";
  }
  return "";
}

std::vector<std::string> seeds(const Options& o) {
  namespace t = ece::perception::test;
  std::vector<std::string> s = {t::asciiFile(), t::binaryFile(), t::compressedFile()};
  for (const t::BadPcd& b : t::badPcdFiles()) s.push_back(b.bytes);
  // Real files: the header and the start of the body (a whole body is too slow to mutate).
  for (const std::string& f : o.seed_files) {
    std::ifstream in(f, std::ios::binary);
    std::string bytes(8192, '\0');
    in.read(bytes.data(), std::streamsize(bytes.size()));
    bytes.resize(std::size_t(in.gcount()));
    if (bytes.empty()) {
      std::cerr << "pcd_fuzz: cannot read seed file " << f << "\n";
      std::exit(2);
    }
    s.push_back(bytes.substr(0, headerEnd(bytes) + 4096));
    s.push_back(bytes.substr(0, headerEnd(bytes)));
  }
  return s;
}

bool parseArgs(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--iterations" && has_value) {
      o.iterations = std::stoull(argv[++i]);
    } else if (a == "--seconds" && has_value) {
      o.seconds = std::stod(argv[++i]);
    } else if (a == "--seed" && has_value) {
      o.seed = std::stoull(argv[++i]);
    } else if (a == "--write-seeds" && has_value) {
      o.write_seeds = argv[++i];
    } else if (!a.empty() && a[0] != '-') {
      o.seed_files.push_back(a);
    } else {
      std::cerr << "usage: pcd_fuzz [--iterations N] [--seconds S] [--seed K] [--write-seeds DIR] [SEED.pcd ...]\n";
      return false;
    }
  }
  return true;
}

// An error message with its numbers left out: the kind of refusal, for the summary.
std::string errorKind(const std::string& e) {
  std::string k;
  for (char c : e)
    if (!(c >= '0' && c <= '9')) k += c;
  return k.substr(0, k.find('\''));
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parseArgs(argc, argv, o)) return 2;
  const std::vector<std::string> pool = seeds(o);
  if (!o.write_seeds.empty()) {
    std::filesystem::create_directories(o.write_seeds);
    for (std::size_t i = 0; i < pool.size(); ++i)
      std::ofstream(o.write_seeds + "/seed" + std::to_string(i) + ".pcd", std::ios::binary) << pool[i];
    std::cout << "pcd_fuzz: " << pool.size() << " seeds written to " << o.write_seeds << "\n";
    return 0;
  }
  Mutator mutator(o.seed);
  const std::string file =
      (std::filesystem::temp_directory_path() / ("pcd_fuzz_" + std::to_string(::getpid()) + ".pcd")).string();
  const auto start = Clock::now();
  std::uint64_t n = 0, accepted = 0;
  double slowest_ms = 0;
  std::map<std::string, std::uint64_t> kinds;
  std::string bug, input, refusal;
  for (; n < o.iterations; ++n) {
    if (std::chrono::duration<double>(Clock::now() - start).count() > o.seconds) break;
    // The seeds themselves first, then mutants of them.
    input = n < pool.size() ? pool[n] : mutator.mutate(pool[n % pool.size()]);
    const auto t0 = Clock::now();
    bug = bugIn(input, &refusal);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    slowest_ms = std::max(slowest_ms, ms);
    if (bug.empty() && ms > 1000) bug = "took " + std::to_string(ms) + " ms";
    if (bug.empty() && n % 64 == 0) bug = fileBug(input, file);
    if (!bug.empty()) break;
    if (refusal.empty())
      ++accepted;
    else
      ++kinds[errorKind(refusal)];
  }
  std::filesystem::remove(file);
  const double s = std::chrono::duration<double>(Clock::now() - start).count();
  std::cout << "pcd_fuzz: " << n << " inputs in " << s << " s (seed " << o.seed << ", " << pool.size()
            << " seed files), " << accepted << " accepted, " << kinds.size() << " kinds of refusal, slowest "
            << slowest_ms << " ms\n";
  std::vector<std::pair<std::uint64_t, std::string>> top;
  for (const auto& [k, c] : kinds) top.emplace_back(c, k);
  std::sort(top.rbegin(), top.rend());
  for (std::size_t i = 0; i < top.size() && i < 12; ++i)
    std::cout << "  " << top[i].first << "  " << top[i].second << "\n";
  if (!bug.empty()) {
    std::ofstream("pcd_fuzz_failure.pcd", std::ios::binary) << input;
    std::cout << "pcd_fuzz: FAILED on input " << n << " (written to pcd_fuzz_failure.pcd): " << bug << "\n";
    return 1;
  }
  return 0;
}

#endif  // ECE_LIBFUZZER
