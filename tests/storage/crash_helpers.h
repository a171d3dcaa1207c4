// Helpers of the cross-process storage tests: running code in a forked child, and checking that
// a database a writer died on is consistent (what `btrl db check` checks, plus the checkpoint,
// its replay rows and its episode rows agreeing with each other).
//
// Thread safety: test code, one thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace btrl::storage::testing {

// Forks; the child runs `body` and _exit()s with its return value (it never returns into the
// test framework). Returns the child's pid.
int ForkChild(const std::function<int()>& body);
// Waits for `pid`: its exit code, or -signal if a signal killed it.
int WaitChild(int pid);
// The same without blocking: nullopt while the child runs.
std::optional<int> PollChild(int pid);

// Creates `db` with sweep 1 and run 1 (obstacle2d bt-sac, 5 contexts, seed 0) holding one
// fixture checkpoint at episode 20 with replay rows [0, first_rows).
void MakeFixtureRun(const std::string& db, int64_t first_rows, size_t state_bytes, int64_t capacity);

// Opens `db` after a writer died and checks with gtest assertions: `btrl db check` passes; the
// newest checkpoint of run 1 verifies and is a fixture checkpoint (storage/testing); the replay
// log holds exactly its live fixture rows; the run's episode rows and curve points end where the
// checkpoint says. Returns the checkpoint's episode (-1 if a check failed).
int ExpectConsistentAfterCrash(const std::string& db);

}  // namespace btrl::storage::testing
