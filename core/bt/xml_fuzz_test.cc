// A bounded random-mutation fuzz test of the XML loader (and of instantiating and ticking what
// loads), built with AddressSanitizer and UndefinedBehaviorSanitizer. Mutations of the seed trees:
// byte flips, tag and attribute deletion and duplication, truncation, random attribute values,
// renamed tags (also to the user control / decorator and custom-port test doubles of
// extension_fakes.h), deep nesting and SubTree self-references. Every input must either load or fail
// with a message; nothing may crash or leak.
//
// Reproducible: iteration i of seed s always builds the same input. Environment:
//   BTRL_FUZZ_SEED (default 20240611), BTRL_FUZZ_ITERATIONS (default 2000000),
//   BTRL_FUZZ_SECONDS (default 20; the run stops at whichever limit comes first),
//   BTRL_FUZZ_START (first iteration, default 0: rerun one failing case with START=i ITERATIONS=1).
// On a sanitizer report the seed, iteration and input are printed (and the input is written to
// $TMPDIR/bt_fuzz_crash.xml).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/bt/parameter_source.h"
#include "core/bt/testing/extension_fakes.h"
#include "core/bt/testing/fake_nodes.h"
#include "core/bt/tree.h"
#include "core/common/random.h"

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/common_interface_defs.h>
#endif

namespace btrl::bt {
namespace {

uint64_t EnvU64(const char* name, uint64_t fallback) {
  const char* v = std::getenv(name);
  return v == nullptr ? fallback : std::strtoull(v, nullptr, 10);
}

std::string SourceDir() {
  const char* env = std::getenv("BTRL_SOURCE_DIR");
  return env != nullptr ? env : BTRL_SOURCE_DIR_DEFAULT;
}

std::vector<std::string> LoadSeeds() {
  std::vector<std::string> seeds;
  for (const char* dir : {"/deploy/trees", "/tests/data/bt/fuzz_seeds", "/tests/data/bt_corpus"}) {
    for (const auto& entry : std::filesystem::directory_iterator(SourceDir() + dir)) {
      if (entry.path().extension() != ".xml") continue;
      std::ifstream in(entry.path());
      std::stringstream text;
      text << in.rdbuf();
      seeds.push_back(text.str());
    }
  }
  return seeds;
}

// What the death callback reports.
struct CrashContext {
  uint64_t seed = 0;
  uint64_t iteration = 0;
  const std::string* input = nullptr;
} g_crash;

void OnSanitizerDeath() {
  std::fprintf(stderr, "\nbt fuzz: crashed at BTRL_FUZZ_SEED=%llu BTRL_FUZZ_START=%llu\n",
               static_cast<unsigned long long>(g_crash.seed),
               static_cast<unsigned long long>(g_crash.iteration));
  if (g_crash.input == nullptr) return;
  const char* tmp = std::getenv("TMPDIR");
  const std::string path = std::string(tmp ? tmp : "/tmp") + "/bt_fuzz_crash.xml";
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(g_crash.input->data(), 1, g_crash.input->size(), f);
    std::fclose(f);
  }
  std::fprintf(stderr, "bt fuzz: input written to %s:\n%s\n", path.c_str(), g_crash.input->c_str());
}

class Mutator {
 public:
  explicit Mutator(Rng rng) : rng_(rng) {}

  // 1-3 mutations; most keep the XML well-formed so the loader's own checks are reached.
  void Mutate(std::string& s) {
    const int n = 1 + static_cast<int>(rng_.UniformInt(3));
    for (int i = 0; i < n; ++i) {
      switch (rng_.UniformInt(17)) {
        case 0: FlipByte(s); break;
        case 1: DeleteTag(s); break;
        case 2: Truncate(s); break;
        case 3: case 4: DeleteElement(s); break;
        case 5: case 6: DuplicateElement(s); break;
        case 7: case 8: DeleteAttribute(s); break;
        case 9: DuplicateAttribute(s); break;
        case 10: case 11: case 12: RandomAttributeValue(s); break;
        case 13: case 14: RenameElement(s); break;
        case 15: DeepNesting(s); break;
        default: SubTreeSelfReference(s); break;
      }
    }
  }

 private:
  size_t Pos(const std::string& s) { return s.empty() ? 0 : rng_.UniformInt(s.size()); }

  template <class T, size_t N>
  const T& Pick(const T (&options)[N]) {
    return options[rng_.UniformInt(N)];
  }

  // A random occurrence of `needle`, or npos.
  size_t Find(const std::string& s, const std::string& needle) {
    const size_t start = Pos(s);
    size_t at = s.find(needle, start);
    if (at == std::string::npos) at = s.find(needle);
    return at;
  }

  void FlipByte(std::string& s) {
    if (s.empty()) return;
    static const char kChars[] = {'<', '>', '/', '"', '=', '{', '}', '(', ')', ';', ',', '@',
                                  '_', ' ', 'a', '1', '-', '.', '\0', '\n', '\xff', '&'};
    s[Pos(s)] = Pick(kChars);
  }

  // The span of the tag starting at a random '<'.
  bool TagSpan(const std::string& s, size_t* begin, size_t* end) {
    *begin = Find(s, "<");
    if (*begin == std::string::npos) return false;
    *end = s.find('>', *begin);
    if (*end == std::string::npos) return false;
    ++*end;
    return true;
  }

  void DeleteTag(std::string& s) {
    size_t b, e;
    if (TagSpan(s, &b, &e)) s.erase(b, e - b);
  }

  void DuplicateTag(std::string& s) {
    size_t b, e;
    if (!TagSpan(s, &b, &e)) return;
    const std::string tag = s.substr(b, e - b);
    const size_t at = Find(s, "<");
    s.insert(at == std::string::npos ? e : at, tag);
  }

  // The span of ` name="value"` around a random '="'.
  bool AttributeSpan(const std::string& s, size_t* begin, size_t* end) {
    const size_t eq = Find(s, "=\"");
    if (eq == std::string::npos) return false;
    const size_t space = s.rfind(' ', eq);
    const size_t close = s.find('"', eq + 2);
    if (space == std::string::npos || close == std::string::npos) return false;
    *begin = space;
    *end = close + 1;
    return true;
  }

  void DeleteAttribute(std::string& s) {
    size_t b, e;
    if (AttributeSpan(s, &b, &e)) s.erase(b, e - b);
  }

  void DuplicateAttribute(std::string& s) {
    size_t b, e;
    if (AttributeSpan(s, &b, &e)) s.insert(e, s.substr(b, e - b));
  }

  void Truncate(std::string& s) { s.resize(Pos(s)); }

  void RandomAttributeValue(std::string& s) {
    const size_t eq = Find(s, "=\"");
    if (eq == std::string::npos) return;
    const size_t close = s.find('"', eq + 2);
    if (close == std::string::npos) return;
    static const char* kValues[] = {
        "", "{", "}", "{}", "{=}", "{@}", "{@x}", "{_p}", "{dx}", "{goal}", "learn(", "learn()",
        "learn(1,0)", "learn(-1, 1)", "learn(nan, 1)", "learn(0, 1e308)", "learn(-1,1,2)",
        "nan", "inf", "-inf", "1e999", "-1", "-2", "0", "3", "2147483648", "abc", "1;2;x", ";",
        "1.0;0.05", "true", "MainTree", "Approach", "SubTree", "4", "3", "&amp;", "&#0;",
        "x := 1", "x = x + 1", "x &gt; 2 ? 'a' : 'b'", "@x := x .. 'y'", "!x", "(((", "1 / 0",
        "SUCCESS", "SKIPPED", "a;b;c", "1;2;3", "goal", "@goal", "1,2", "1,2;3,4", ",", "1,",
        ",;,", "FAST", "SLOW", "RED", "m == SLOW", "m := FAST", "9223372036854775808"};
    std::string value = Pick(kValues);
    if (rng_.UniformInt(8) == 0) value = std::string(1 + rng_.UniformInt(5000), 'x');
    if (rng_.UniformInt(8) == 0) value = std::to_string(rng_.Uniform(-1e6, 1e6));
    s.replace(eq + 2, close - eq - 2, value);
  }

  // A whole element at a random start tag: [*begin, *end), its name at [begin + 1, *name_end),
  // and its closing tag at *close (npos when self-closing).
  bool ElementSpan(const std::string& s, size_t* begin, size_t* end, size_t* name_end,
                   size_t* close) {
    size_t b = Find(s, "<");
    while (b != std::string::npos && b + 1 < s.size() &&
           (s[b + 1] == '/' || s[b + 1] == '?' || s[b + 1] == '!')) {
      b = s.find('<', b + 1);
    }
    if (b == std::string::npos) return false;
    size_t ne = b + 1;
    while (ne < s.size() && std::isalnum(static_cast<unsigned char>(s[ne]))) ++ne;
    const size_t gt = s.find('>', b);
    if (ne == b + 1 || gt == std::string::npos) return false;
    *begin = b;
    *name_end = ne;
    if (s[gt - 1] == '/') {
      *end = gt + 1;
      *close = std::string::npos;
      return true;
    }
    const std::string closing = "</" + s.substr(b + 1, ne - b - 1) + ">";
    const size_t c = s.find(closing, gt);
    if (c == std::string::npos) return false;
    *end = c + closing.size();
    *close = c;
    return true;
  }

  void DeleteElement(std::string& s) {
    size_t b, e, ne, c;
    if (ElementSpan(s, &b, &e, &ne, &c)) s.erase(b, e - b);
  }

  void DuplicateElement(std::string& s) {
    size_t b, e, ne, c;
    if (ElementSpan(s, &b, &e, &ne, &c)) s.insert(e, s.substr(b, e - b));
  }

  void RenameElement(std::string& s) {
    static const char* kNames[] = {
        "Sequence", "SequenceWithMemory", "ReactiveSequence", "Fallback", "ReactiveFallback",
        "Parallel", "Inverter", "ForceSuccess", "ForceFailure", "RetryUntilSuccessful", "Repeat",
        "KeepRunningUntilFailure", "Timeout", "Delay", "AlwaysSuccess", "AlwaysFailure",
        "SubTree", "Action", "Condition", "Control", "Decorator", "BehaviorTree", "root",
        "TreeNodesModel", "include", "Cond", "Sync", "Act", "Move", "MoveRelative", "MoveTo",
        "NotColliding", "Unknown", "Script", "ScriptCondition", "SetBlackboard",
        "UnsetBlackboard", "Sleep", "WasEntryUpdated", "AsyncSequence", "AsyncFallback",
        "ParallelAll", "IfThenElse", "WhileDoElse", "TryCatch", "Switch2", "Switch3", "RunOnce",
        "Precondition", "LoopInt", "LoopDouble", "LoopString", "SkipUnlessUpdated",
        "WaitValueUpdate", "TurnTaker", "Twice", "GoToPose"};
    size_t b, e, ne, c;
    if (!ElementSpan(s, &b, &e, &ne, &c)) return;
    const std::string name = Pick(kNames);
    const size_t old_size = ne - b - 1;
    if (c != std::string::npos) s.replace(c + 2, old_size, name);
    s.replace(b + 1, old_size, name);
  }

  void DeepNesting(std::string& s) {
    size_t b, e;
    if (!TagSpan(s, &b, &e) || e < 2 || s[e - 2] != '/') return;  // a self-closing element
    const int depth = 1 + static_cast<int>(rng_.UniformInt(150));
    std::string open, close;
    for (int i = 0; i < depth; ++i) {
      open += "<Inverter>";
      close += "</Inverter>";
    }
    s.insert(e, close);
    s.insert(b, open);
  }

  void SubTreeSelfReference(std::string& s) {
    static const char* kIds[] = {"MainTree", "Approach", "Retreat", "Nope"};
    const std::string id = Pick(kIds);
    if (rng_.UniformInt(2) == 0) {
      const size_t at = Find(s, "ID=\"");
      if (at == std::string::npos) return;
      const size_t close = s.find('"', at + 4);
      if (close != std::string::npos) s.replace(at + 4, close - at - 4, id);
    } else {
      size_t b, e;
      if (TagSpan(s, &b, &e)) s.insert(e, "<SubTree ID=\"" + id + "\"/>");
    }
  }

  Rng rng_;
};

// Random parameters, now and then not finite.
class RandomSource : public ParameterSource {
 public:
  explicit RandomSource(Rng rng) : rng_(rng) {}
  Status SelectParameters(const ParameterizedAction&, std::span<double> theta) override {
    if (rng_.UniformInt(50) == 0) return UnavailableError("no policy");
    for (double& t : theta) t = rng_.UniformInt(40) == 0 ? std::nan("") : rng_.Uniform(-2, 2);
    return Status::Ok();
  }

 private:
  Rng rng_;
};

// "fuzz.xml:12: unknown node ID \"X\": ..." -> "unknown node ID", to count kinds of errors.
std::string ErrorKind(const std::string& message) {
  size_t start = message.find(": ");
  start = start == std::string::npos ? 0 : start + 2;
  size_t end = message.find_first_of("\"':(<0123456789", start);
  if (end == std::string::npos) end = message.size();
  return message.substr(start, std::min<size_t>(end - start, 48));
}

TEST(XmlFuzzTest, MutatedTreesLoadOrFailWithAMessageAndNeverCrash) {
  const uint64_t seed = EnvU64("BTRL_FUZZ_SEED", 20240611);
  const uint64_t start = EnvU64("BTRL_FUZZ_START", 0);
  const uint64_t iterations = EnvU64("BTRL_FUZZ_ITERATIONS", 2000000);
  const auto budget = std::chrono::seconds(EnvU64("BTRL_FUZZ_SECONDS", 20));
#if defined(__SANITIZE_ADDRESS__)
  __sanitizer_set_death_callback(&OnSanitizerDeath);
#endif
  const std::vector<std::string> seeds = LoadSeeds();
  ASSERT_GE(seeds.size(), 10u);

  testing::Harness h;
  ASSERT_TRUE(testing::RegisterExtensionFakes(h.factory).ok());
  const Rng base(seed);
  const auto t0 = std::chrono::steady_clock::now();
  uint64_t done = 0, loaded = 0, ticked = 0;
  std::map<std::string, int> kinds;
  std::string input;
  g_crash.seed = seed;
  g_crash.input = &input;
  for (uint64_t i = start; i < start + iterations; ++i) {
    if ((i & 63) == 0 && std::chrono::steady_clock::now() - t0 > budget) break;
    Rng rng = base.Derive({i});
    g_crash.iteration = i;
    input = seeds[rng.UniformInt(seeds.size())];
    Mutator(rng.Derive({"mutate"})).Mutate(input);

    auto tree = Tree::FromText(input, h.factory, "fuzz.xml");
    ++done;
    if (!tree.ok()) {
      ASSERT_FALSE(tree.status().message().empty()) << "iteration " << i << ":\n" << input;
      if (tree.status().code() == StatusCode::kInvalidArgument) {
        ASSERT_EQ(tree.status().message().rfind("fuzz.xml:", 0), 0u)
            << "iteration " << i << ": " << tree.status() << "\n" << input;
      }
      ++kinds[ErrorKind(tree.status().message())];
      continue;
    }
    ++loaded;
    RandomSource source(rng.Derive({"params"}));
    ManualClock clock;
    testing::ScriptHost host;
    auto instance = (*tree)->Instantiate({.host = &host, .params = &source, .clock = &clock});
    if (!instance.ok()) {
      ASSERT_FALSE(instance.status().message().empty()) << "iteration " << i;
      continue;
    }
    ++ticked;
    for (int t = 0; t < 25; ++t) {
      const NodeStatus s = (*instance)->Tick();
      ASSERT_NE(s, NodeStatus::kIdle) << "iteration " << i;
      clock.AdvanceMicros(5000);
    }
    if (rng.UniformInt(2) == 0) (*instance)->Halt();
    if (!(*instance)->error().ok()) {
      ASSERT_FALSE((*instance)->error().message().empty()) << "iteration " << i;
    }
  }
  g_crash.input = nullptr;
  std::printf("bt fuzz: seed %llu, %llu inputs (from %llu), %llu loaded, %llu ticked\n",
              static_cast<unsigned long long>(seed), static_cast<unsigned long long>(done),
              static_cast<unsigned long long>(start), static_cast<unsigned long long>(loaded),
              static_cast<unsigned long long>(ticked));
  std::vector<std::pair<int, std::string>> top;
  for (const auto& [kind, count] : kinds) top.emplace_back(count, kind);
  std::sort(top.rbegin(), top.rend());
  for (size_t k = 0; k < top.size() && k < 25; ++k) {
    std::printf("  %8d  %s\n", top[k].first, top[k].second.c_str());
  }
  // The mutations must reach both sides of the loader: trees that load and tick (about 15% of
  // inputs in a clean run), and refusals of several distinct kinds (a fuzzer stuck on one parse
  // error, or one that never breaks a tree, tests nothing).
  EXPECT_GT(done, 1000u) << "too few inputs in the time budget to mean anything";
  EXPECT_GT(loaded, done / 50) << "under 2% of the mutated trees loaded";
  EXPECT_GE(ticked * 10, loaded * 9) << "over 10% of the trees that loaded failed to instantiate";
  EXPECT_GE(kinds.size(), 3u) << "fewer than 3 distinct kinds of refusal";
}

}  // namespace
}  // namespace btrl::bt
