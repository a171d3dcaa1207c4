cmake_minimum_required(VERSION 3.25)
project(btrl VERSION 0.1.0 LANGUAGES CXX)

# Options: plain switches with defaults; the README's two commands use the defaults.
option(BTRL_BUILD_TESTS "Build unit, integration and fuzz tests" ON)
option(BTRL_WERROR "Treat compiler warnings as errors" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# RelWithDebInfo defaults to -O2; the engine and rollouts are hot loops, so use -O3 everywhere.
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O3 -g -DNDEBUG")

add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers)
if(BTRL_WERROR)
  add_compile_options(-Werror)
endif()

include_directories(${PROJECT_SOURCE_DIR})

if(BTRL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
include(cmake/btrl_helpers.cmake)

# Imported targets are directory-scoped: find packages used by several modules here.
find_package(Torch REQUIRED)
find_package(tinyxml2 REQUIRED)

# Dependency order: each module may only use the ones added before it.
add_subdirectory(core/common)
add_subdirectory(core/bt)
add_subdirectory(core/tasks)
add_subdirectory(core/rl)
add_subdirectory(core/bo)
add_subdirectory(idl)
add_subdirectory(workers/robot)         # robot interface + safety limits (pure)
add_subdirectory(workers/rollout)
add_subdirectory(workers/sim)
add_subdirectory(storage)
add_subdirectory(services/config)
add_subdirectory(services/train)      # btrl_run_setup (no LibTorch), btrl_train
add_subdirectory(services/pki)        # DDS-Security PKI (OpenSSL): btrl pki
add_subdirectory(services/common)     # the Fast DDS adapter
add_subdirectory(workers/app)         # btrl worker
add_subdirectory(services/learner)    # btrl learner
add_subdirectory(scheduler)           # sweep policy (pure) + btrl scheduler
add_subdirectory(scheduler/sim)       # btrl-placement-sim: discrete-event simulation of the placement policy
add_subdirectory(services/runner)
add_subdirectory(services/report)     # btrl report (no LibTorch)
add_subdirectory(services/cli)
if(BTRL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
