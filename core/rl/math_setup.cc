#include "core/rl/math_setup.h"

#include <ATen/Context.h>
#include <ATen/Parallel.h>
#include <dlfcn.h>

#include <cstdlib>

namespace btrl::rl {

void ConfigureLearnerMath() {
  // Child processes (and OpenBLAS if it initialises after us) read these.
  setenv("OPENBLAS_NUM_THREADS", "1", 0);
  setenv("OMP_NUM_THREADS", "1", 0);
  at::set_num_threads(1);
  // OpenBLAS may already have started its pool when the library was loaded; tell it directly. The
  // symbol is looked up at run time so the build does not depend on which BLAS is installed.
  using SetThreads = void (*)(int);
  if (auto fn = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) fn(1);
  at::globalContext().setFlushDenormal(true);
}

}  // namespace btrl::rl
