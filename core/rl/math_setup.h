// Process/thread set-up for learner math:
//  - LibTorch and OpenBLAS use one thread each. Learners get parallelism from running several
//    processes; two BLAS threads per learner on a 2-core machine oversubscribe and run 3-4x slower.
//  - Denormal floats are flushed to zero on the calling thread (FTZ/DAZ). Adam's moments of
//    parameters whose gradient is exactly zero (dead ReLU units) decay geometrically into the
//    denormal range, where every arithmetic instruction takes a slow microcode path; flushing them
//    changes results only below 1e-38 and keeps them deterministic.
// Call once per learner thread, before any tensor work.
#pragma once

namespace btrl::rl {

void ConfigureLearnerMath();

}  // namespace btrl::rl
