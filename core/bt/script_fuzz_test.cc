// Fuzz test of the script compiler and evaluator, built with ASan and UBSan (bt_fuzz_test). Three
// input families, for a bounded time (BTRL_SCRIPT_FUZZ_SECONDS, default 10 s in total):
//  - scripts generated from the grammar: every one must compile, and evaluate without a crash
//    (evaluation may fail: unset keys, type errors, division by zero);
//  - those scripts with random byte edits: must never crash; some compile, most do not;
//  - random bytes from the script alphabet: must never crash, and almost all are rejected.
// Deterministic (fixed seed), so a failure replays.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <random>
#include <string>

#include "core/bt/internal/script.h"

namespace btrl::bt::internal {
namespace {

class Gen {
 public:
  explicit Gen(uint64_t seed) : rng_(seed) {}

  std::string Script() {
    std::string s;
    const int n = 1 + Pick(3);
    for (int i = 0; i < n; ++i) {
      if (i > 0) s += "; ";
      s += Pick(3) == 0 ? Key() + Choose({" := ", " = ", " += ", " *= "}) + Expr(0) : Expr(0);
    }
    return s;
  }

  std::string Mutate(std::string s) {
    const int edits = 1 + Pick(3);
    for (int i = 0; i < edits && !s.empty(); ++i) {
      const size_t at = Pick(static_cast<int>(s.size()));
      switch (Pick(3)) {
        case 0: s.erase(at, 1); break;
        case 1: s.insert(at, 1, RandomChar()); break;
        default: s[at] = RandomChar(); break;
      }
    }
    return s;
  }

  std::string Garbage() {
    std::string s;
    const int n = 1 + Pick(40);
    for (int i = 0; i < n; ++i) s += RandomChar();
    return s;
  }

  int Pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }

 private:
  std::string Choose(std::initializer_list<const char*> options) {
    auto it = options.begin();
    std::advance(it, Pick(static_cast<int>(options.size())));
    return *it;
  }
  std::string Key() { return Choose({"a", "b", "msg", "@root_n", "flag"}); }
  char RandomChar() {
    static constexpr char kAlphabet[] = "abz019_@'\" .()+-*/&|^~!=<>?:;,#\\\t";
    return kAlphabet[Pick(sizeof(kAlphabet) - 1)];
  }
  std::string Expr(int depth) {
    if (depth > 5 || Pick(3) == 0) return Atom(depth);
    switch (Pick(4)) {
      case 0:
        return Expr(depth + 1) +
               Choose({" + ", " - ", " * ", " / ", " .. ", " & ", " | ", " ^ ", " == ", " != ",
                       " < ", " <= ", " > ", " >= ", " && ", " || "}) +
               Expr(depth + 1);
      case 1: return Choose({"-", "!", "~"}) + Atom(depth);
      case 2: return Expr(depth + 1) + " ? " + Expr(depth + 1) + " : " + Expr(depth + 1);
      default: return "(" + Expr(depth + 1) + ")";
    }
  }
  std::string Atom(int depth) {
    switch (Pick(7)) {
      case 0: return std::to_string(Pick(1000));
      case 1: return "3.25";
      case 2: return "'txt'";
      case 3: return Choose({"true", "false"});
      case 4: return Choose({"RED", "BLUE"});
      case 5: return "0x" + std::to_string(10 + Pick(80));
      default: return Key();
    }
  }

  std::mt19937_64 rng_;
};

struct Env {
  Env() : slots(16), declared(16, 1) {
    for (Slot& s : slots) s.dynamic = true;
  }
  int Resolve(std::string_view key, bool root) {
    const std::string k = std::string(root ? "@" : "") + std::string(key);
    auto [it, fresh] = index.emplace(k, static_cast<int>(index.size()));
    if (it->second >= static_cast<int>(slots.size())) return -1;  // "cannot use key" path
    return it->second;
  }
  std::map<std::string, int> index;
  std::vector<Slot> slots;
  std::vector<uint8_t> declared;
};

TEST(ScriptFuzzTest, CompilerAndEvaluatorSurviveGeneratedMutatedAndRandomScripts) {
  const char* env_seconds = std::getenv("BTRL_SCRIPT_FUZZ_SECONDS");
  const double budget = env_seconds != nullptr ? std::atof(env_seconds) : 10.0;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration<double>(budget);
  const ScriptEnums enums = {{"RED", 1}, {"BLUE", 4}};
  Gen gen(20261216);
  long generated = 0, generated_ok = 0, evaluated_ok = 0;
  long mutated = 0, mutated_ok = 0;
  long garbage = 0, garbage_ok = 0;
  while (std::chrono::steady_clock::now() < deadline || generated < 2000) {
    Env env;
    const ScriptKeyResolver resolve = [&](std::string_view k, bool root) {
      return env.Resolve(k, root);
    };
    const std::string valid = gen.Script();
    auto compiled = CompileScript(valid, resolve, enums);
    ++generated;
    if (compiled.ok()) {
      ++generated_ok;
      ScriptValue out;
      ScriptEnv e{env.slots.data(), &env.declared, nullptr};
      // Twice: the first run creates entries the second reads.
      if (EvalScript(*compiled, e, &out).ok()) ++evaluated_ok;
      (void)EvalScript(*compiled, e, &out);
      (void)InferScriptType(*compiled, compiled->statements.back(), [](int) { return -1; });
    } else {
      ADD_FAILURE() << "a grammar-generated script was rejected: " << valid << "\n"
                    << compiled.status();
    }
    const std::string bent = gen.Mutate(valid);
    ++mutated;
    if (auto m = CompileScript(bent, resolve, enums); m.ok()) {
      ++mutated_ok;
      ScriptValue out;
      (void)EvalScript(*m, ScriptEnv{env.slots.data(), &env.declared, nullptr}, &out);
    }
    ++garbage;
    if (auto g = CompileScript(gen.Garbage(), resolve, enums); g.ok()) {
      ++garbage_ok;
      ScriptValue out;
      (void)EvalScript(*g, ScriptEnv{env.slots.data(), &env.declared, nullptr}, &out);
    }
  }
  std::printf("script fuzz: %ld generated (%ld compiled, %ld evaluated cleanly), %ld mutated "
              "(%ld compiled), %ld random (%ld compiled)\n",
              generated, generated_ok, evaluated_ok, mutated, mutated_ok, garbage, garbage_ok);
  EXPECT_EQ(generated_ok, generated);
  EXPECT_GT(evaluated_ok, generated / 20) << "some generated scripts evaluate cleanly";
  EXPECT_GT(mutated_ok, 0) << "some edits keep a script valid";
  EXPECT_LT(mutated_ok, mutated) << "most edits break it";
  EXPECT_LT(garbage_ok, garbage / 10) << "random text is almost always rejected";
}

TEST(ScriptFuzzTest, PathologicalInputsAreRejectedWithoutExhaustingTheStack) {
  Env env;
  const ScriptKeyResolver resolve = [&](std::string_view k, bool root) { return env.Resolve(k, root); };
  // Built with append: GCC 12 warns falsely (-Wrestrict) on "a" + std::string(n, c) under ASan.
  const auto repeat = [](std::string head, size_t n, char c, std::string tail) {
    head.append(n, c);
    head.append(tail);
    return head;
  };
  for (const std::string& s : {repeat("", 100000, '(', ""), repeat("", 100000, '!', "1"),
                               repeat("", 50000, '-', ""), repeat("a", 100000, '?', ""),
                               repeat("", 100000, '\'', ""), repeat("1", 20000, '+', "")}) {
    EXPECT_FALSE(CompileScript(s, resolve, {}).ok());
  }
  std::string long_chain = "1";
  for (int i = 0; i < 600; ++i) long_chain += " + 1";
  EXPECT_FALSE(CompileScript(long_chain, resolve, {}).ok()) << "too many expressions";
}

}  // namespace
}  // namespace btrl::bt::internal
