// Pins LibTorch and OpenBLAS to one thread each. Learners get their parallelism from running several
// processes; two BLAS threads per learner on a 2-core machine oversubscribe and run 3-4x slower.
// Call once at process start, before any tensor work. Thread safety: call from the main thread.
#pragma once

namespace btrl::rl {

void UseSingleThreadedMath();

}  // namespace btrl::rl
