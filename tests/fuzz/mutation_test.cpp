// The scene readers under hostile input, deterministically, on every CI run and without clang:
// the shipped scenes and a few hand-written hostile seeds are replayed, then mutated with a fixed
// seed (byte flips, interesting bytes, insertions of tokens, deletions, splices between files,
// number edits, duplicated ranges, deep nesting, truncation). Every input must keep the property
// of scene_fuzz.hpp. QTRACE_MUTATIONS=N (default 8000) and QTRACE_MUTATION_SEED=S change the run;
// a failing input is saved under the system temp folder for replay. QTRACE_MUTATION_SAMPLE=DIR
// also writes every 100th input to DIR, to run the qtrace command on (docs/reliability.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scene_fuzz.hpp"

namespace qtrace::fuzz {
namespace {
namespace fs = std::filesystem;

struct Input {
  Format format;
  std::string name, text;
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<Input> corpus() {
  std::vector<Input> out;
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(QTRACE_TEST_SOURCE_DIR) / "scenes")) {
    if (e.is_regular_file() && (e.path().extension() == ".json" || e.path().extension() == ".csg")) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    out.push_back({f.extension() == ".json" ? Format::Json : Format::Csg, f.filename().string(), read_file(f)});
  }
  return out;
}

// Hand-written seeds near the edges the fuzzer should explore (all rejected or accepted cleanly).
std::vector<Input> hostile_seeds() {
  return {
      {Format::Json, "tiny-scale", R"({"qtrace_scene":1,"root":{"type":"scale","s":[1,1,1e-300],"children":[{"type":"sphere","r":1}]}})"},
      {Format::Json, "tiny-matrix", R"({"qtrace_scene":1,"root":{"type":"matrix","m":[[1e-120,1e-120,0,0],[-1e-120,1e-120,0,0],[0,0,1e-120,0],[0,0,0,1]],"children":[{"type":"sphere","r":1}]}})"},
      {Format::Json, "escape-key", "{\"qtrace_scene\":1,\"\\u001b]0;pwned\\u0007\\u001b[2K\\rqtrace: ok\\u009b\":1}"},
      {Format::Json, "smooth", R"({"qtrace_scene":1,"camera":{"eye":[0,0,5],"target":[0,0,0],"fov_y":179.9},"root":{"type":"smooth_difference","k":0.3,"color":[1,0,0],"children":[{"type":"torus","R":1,"r":0.2,"axis":"x"},{"type":"cone","r1":0,"r2":1,"h":2},{"type":"offset","r":-0.1,"children":[{"type":"plane","normal":[0,1,0],"d":0}]}]}})"},
      {Format::Csg, "tiny-multmatrix", "multmatrix([[1e-120,1e-120,0,0],[-1e-120,1e-120,0,0],[0,0,1e-120,0],[0,0,0,1]]) { cube(1); }"},
      {Format::Csg, "children-of-primitive", "sphere(r=1) { cube(5); }\n%cylinder(h=1,r1=1,r2=0,center=true);\n"},
      {Format::Csg, "minkowski", "minkowski(){cube([1,2,3]);sphere($fn=8,r=0.5);}\ncolor([1,0,0,1]){difference(){sphere(d=3);*cube();}}"},
  };
}

const std::vector<std::string> kBytes = {"{", "}", "[", "]", "\"", "\\", ",", ":", "0", "-", "e", ".", " ", "\n", ";",
                                         "(", ")", "=", "%", "*", "/", "$", std::string(1, '\0'), "\x1b", "\x7f",
                                         "\xc2", "\x9b", "\xff", "\x80"};
const std::vector<std::string> kJsonTokens = {
    "\"type\"", "\"children\"", "\"sphere\"", "\"scale\"", "\"matrix\"", "\"union\"", "\"plane\"", "\"complement\"",
    "\"s\"", "\"m\"", "\"r\"", "\"k\"", "\"color\"", "\"camera\"", "null", "true", "false", "[]", "{}", "[1,2,3]",
    "\"\\u009b\"", "\"\\u001b\"", "\"\\ud800\"", "\"\\ud83d\\ude00\"", "\"\\q\"", ":", ",", "\"root\":"};
const std::vector<std::string> kCsgTokens = {
    "group(){", "union(){", "difference(){", "intersection(){", "render(){", "color([1,0,0,1]){",
    "multmatrix([[1e-120,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]){", "multmatrix([[0,1,0,0],[-1,0,0,0],[0,0,1,0],[0,0,0,1]]){",
    "minkowski(){", "sphere(r=1);", "cube(size=[1,1,1],center=true);", "cylinder(h=1,r1=1,r2=0);", "}", "%", "*", "#",
    "!", "$fn=", "inf", "nan", "undef", "/*", "*/", "//", "\"str\\n\"", "polyhedron(points=[[0,0,0]]);"};
const std::vector<std::string> kNumbers = {
    "0", "-1", "1e9", "1e10", "1e-6", "1e6", "1e-7", "5e-324", "1e-309", "1e-120", "1e308", "1e999", "-0.0", "1e+9",
    "2.2250738585072011e-308", "123456789012345678901234567890", "0." + std::string(400, '0') + "1", "0.5", "1e-300"};

constexpr std::size_t kMaxInput = std::size_t{1} << 20;  // keeps every input cheap

class Mutator {
 public:
  Mutator(std::uint64_t seed, const std::vector<Input>& pool) : rng_(seed), pool_(pool) {}

  Input mutate(const Input& base) {
    Input in = base;
    const int steps = 1 + below(4);
    for (int i = 0; i < steps; ++i) step(in);
    if (in.text.size() > kMaxInput) in.text.resize(kMaxInput);
    return in;
  }

 private:
  std::mt19937_64 rng_;
  const std::vector<Input>& pool_;

  int below(int n) { return static_cast<int>(rng_() % static_cast<std::uint64_t>(n)); }
  std::size_t pos(const std::string& s) { return s.empty() ? 0 : rng_() % (s.size() + 1); }
  template <class T>
  const T& pick(const std::vector<T>& v) { return v[rng_() % v.size()]; }

  void step(Input& in) {
    std::string& t = in.text;
    switch (below(10)) {
      case 0:  // flip a bit
        if (!t.empty()) t[rng_() % t.size()] ^= static_cast<char>(1 << below(8));
        break;
      case 1:  // an interesting byte
        if (!t.empty()) t.replace(rng_() % t.size(), 1, pick(kBytes));
        break;
      case 2:  // insert a token of the format
        t.insert(pos(t), pick(in.format == Format::Json ? kJsonTokens : kCsgTokens));
        break;
      case 3: {  // delete a range
        const std::size_t p = pos(t), n = 1 + rng_() % (below(4) == 0 ? t.size() / 4 + 1 : 16);
        t.erase(std::min(p, t.size()), n);
        break;
      }
      case 4: {  // splice a range of another input of the same format
        const Input& other = pick(pool_);
        if (other.format != in.format || other.text.empty()) break;
        const std::size_t a = rng_() % other.text.size(), n = 1 + rng_() % 256;
        const std::size_t p = pos(t);
        t.replace(p, rng_() % 64, other.text.substr(a, n));
        break;
      }
      case 5: {  // replace a number
        std::vector<std::size_t> starts;
        for (std::size_t i = 0; i < t.size(); ++i) {
          const bool digit = t[i] >= '0' && t[i] <= '9';
          const char prev = i ? t[i - 1] : ' ';
          if (digit && !(prev >= '0' && prev <= '9') && prev != '.' && prev != 'e') starts.push_back(i);
        }
        if (starts.empty()) break;
        const std::size_t s = pick(starts);
        std::size_t e = s;
        while (e < t.size() && std::string_view("0123456789.eE+-").find(t[e]) != std::string_view::npos) ++e;
        t.replace(s, e - s, pick(kNumbers));
        break;
      }
      case 6: {  // duplicate a range many times (exercises the value and array limits)
        if (t.empty()) break;
        const std::size_t a = rng_() % t.size(), n = 1 + rng_() % 32;
        const std::string piece = t.substr(a, n);
        std::string rep;
        for (int k = 1 + below(2000); k > 0 && rep.size() < kMaxInput / 2; --k) rep += piece;
        t.insert(a, rep);
        break;
      }
      case 7:  // deep nesting around the root
        nest(in, 1 + below(below(2) ? 40 : 700));
        break;
      case 8:  // truncate
        t.resize(pos(t));
        break;
      default:  // a whole other input of the format, or the empty text
        if (below(8) == 0) {
          t.clear();
        } else if (const Input& o = pick(pool_); o.format == in.format) {
          t = o.text;
        }
        break;
    }
  }

  void nest(Input& in, int levels) {
    std::string open, close;
    if (in.format == Format::Json) {
      const std::size_t root = in.text.find("\"root\":");
      if (root == std::string::npos) return;
      const char* kinds[] = {R"({"type":"union","children":[)", R"({"type":"scale","s":10,"children":[)",
                             R"({"type":"rotate","axis":[1,1,0],"deg":30,"children":[)", R"({"type":"offset","r":0,"children":[)"};
      const std::string k = kinds[below(4)];
      for (int i = 0; i < levels; ++i) open += k, close += "]}";
      // Close after the root's value: the last '}' of the document closes the top-level object.
      const std::size_t end = in.text.rfind('}');
      if (end == std::string::npos || end < root) return;
      in.text.insert(end, close);
      in.text.insert(root + 7, open);
    } else {
      const char* kinds[] = {"group(){", "multmatrix([[10,0,0,0],[0,10,0,0],[0,0,10,0],[0,0,0,1]]){", "color([0,1,0,1]){"};
      const std::string k = kinds[below(3)];
      for (int i = 0; i < levels; ++i) open += k, close += "}";
      in.text = open + in.text + close;
    }
  }
};

std::uint64_t env_number(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtoull(v, nullptr, 10) : fallback;
}

// Records a failing input for replay and reports it.
void report(const Input& in, const std::string& problem, std::uint64_t index) {
  const fs::path file = fs::temp_directory_path() /
                        ("qtrace-fuzz-failure-" + std::to_string(index) + (in.format == Format::Json ? ".json" : ".csg"));
  std::ofstream(file, std::ios::binary) << in.text;
  ADD_FAILURE() << "input " << index << " (from " << in.name << ", saved as " << file.string() << "): " << problem;
}

TEST(FuzzReplay, ShippedScenesAreAccepted) {
  for (const Input& in : corpus()) {
    const Outcome out = check_scene_text(in.format, in.text);
    EXPECT_TRUE(out.accepted) << in.name << ": " << out.problem;
  }
  for (const Input& in : hostile_seeds()) {
    const Outcome out = check_scene_text(in.format, in.text);
    EXPECT_EQ(out.problem, "") << in.name;
  }
}

TEST(FuzzReplay, SeededMutationsKeepTheProperty) {
  std::vector<Input> pool = corpus();
  for (Input& s : hostile_seeds()) pool.push_back(std::move(s));
  const std::uint64_t count = env_number("QTRACE_MUTATIONS", 8000);
  const std::uint64_t seed = env_number("QTRACE_MUTATION_SEED", 1);
  Mutator mutator(seed, pool);
  std::mt19937_64 choose(seed ^ 0x9e3779b97f4a7c15ull);
  std::uint64_t accepted = 0, failures = 0;
  double slowest_ms = 0.0;
  std::size_t slowest_index = 0;
  const char* sample = std::getenv("QTRACE_MUTATION_SAMPLE");
  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t i = 0; i < count && failures < 10; ++i) {
    const Input in = mutator.mutate(pool[choose() % pool.size()]);
    if (sample && *sample && i % 100 == 0) {
      std::ofstream(fs::path(sample) / ("m" + std::to_string(i) + (in.format == Format::Json ? ".json" : ".csg")),
                    std::ios::binary)
          << in.text;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const Outcome out = check_scene_text(in.format, in.text);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (ms > slowest_ms) slowest_ms = ms, slowest_index = i;
    accepted += out.accepted;
    if (!out.problem.empty()) {
      ++failures;
      report(in, out.problem, i);
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Reported, not asserted: the time limit for a hang is the harness's (ctest's timeout).
  std::printf("  %llu inputs (seed %llu): %llu accepted, %llu rejected with an InputError, %llu failures; %.1f s, "
              "slowest input %zu: %.1f ms\n",
              static_cast<unsigned long long>(count), static_cast<unsigned long long>(seed),
              static_cast<unsigned long long>(accepted), static_cast<unsigned long long>(count - accepted - failures),
              static_cast<unsigned long long>(failures), seconds, slowest_index, slowest_ms);
  EXPECT_GT(accepted, count / 50) << "the mutations should keep some inputs valid, or the emitter is never reached";
}

}  // namespace
}  // namespace qtrace::fuzz
