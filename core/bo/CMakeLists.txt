# btrl_bo: BT-BO, Gaussian-process Bayesian optimisation (Matérn 5/2 ARD GP, expected improvement,
# Latin-hypercube design). Eigen and btrl_common only: no LibTorch, Bullet, DDS or SQLite.
# GLOBAL: modules added later (a BT-BO worker method) link btrl_bo and see its Eigen target.
find_package(Eigen3 3.3 REQUIRED NO_MODULE GLOBAL)

add_library(btrl_bo latin_hypercube.cc matern52_kernel.cc box_minimiser.cc jittered_cholesky.cc
                    marginal_likelihood.cc gaussian_process.cc expected_improvement.cc acquisition.cc bayesian_optimiser.cc)
target_link_libraries(btrl_bo PUBLIC btrl_common Eigen3::Eigen)

btrl_test(NAME bo_test
  SOURCES latin_hypercube_test.cc matern52_kernel_test.cc box_minimiser_test.cc jittered_cholesky_test.cc
          marginal_likelihood_test.cc gaussian_process_test.cc expected_improvement_test.cc
          acquisition_test.cc bayesian_optimiser_test.cc
  LIBS btrl_bo TIMEOUT 120)

add_executable(bo_bench bo_bench.cc)
target_link_libraries(bo_bench PRIVATE btrl_bo)
