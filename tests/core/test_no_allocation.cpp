// The dynamics functions promise no allocation per call (Data is sized once). Eigen allocates with
// std::malloc, not operator new, so this executable interposes malloc and its relatives (through glibc's
// __libc_* entry points) to count allocations between two markers; it is separate from the other tests so
// that the replacement affects nothing else.
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <memory>
#include <random>

#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/dynamics/filtered_regressor.hpp"
#include "ntvarm/model/builtin_robots.hpp"

namespace {
std::atomic<long> allocations{0};
int* volatile sink = nullptr;  // keeps the self-check's allocation from being optimized away
}  // namespace

#if defined(__GLIBC__)
#define NTVARM_COUNTS_ALLOCATIONS 1
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) { return memalign(alignment, size); }
int posix_memalign(void** p, std::size_t alignment, std::size_t size) {
  *p = memalign(alignment, size);
  return *p != nullptr || size == 0 ? 0 : ENOMEM;
}
void free(void* p) { __libc_free(p); }
}
#endif

namespace ntvarm {
namespace {

using Eigen::VectorXd;

// Allocations made by f, run after one warm-up call.
template <class F>
long allocations_of(F&& f) {
  f();
  const long before = allocations.load();
  f();
  return allocations.load() - before;
}

TEST(NoAllocation, DynamicsCallsDoNotAllocate) {
#if !defined(NTVARM_COUNTS_ALLOCATIONS)
  GTEST_SKIP() << "allocation counting needs glibc";
#endif
  for (const Model& model : {builtin_robot("thesis2link"), builtin_robot("puma560")}) {
    Data data(model);
    const auto n = static_cast<Eigen::Index>(model.dof());
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    VectorXd q(n), qd(n), qdd(n), x(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      q(i) = 3 * u(rng);
      qd(i) = 2 * u(rng);
      qdd(i) = 5 * u(rng);
      x(i) = u(rng);
    }
    EXPECT_EQ(allocations_of([&] { rnea(model, data, q, qd, qdd); }), 0) << model.name;
    EXPECT_EQ(allocations_of([&] { passivity_rnea(model, data, q, qd, x, qdd); }), 0) << model.name;
    EXPECT_EQ(allocations_of([&] { gravity_torque(model, data, q); }), 0) << model.name;
    EXPECT_EQ(allocations_of([&] { forward_kinematics(model, data, q); }), 0) << model.name;
    EXPECT_EQ(allocations_of([&] { inertia_matrix(model, data, q); }), 0) << model.name;
    EXPECT_EQ(allocations_of([&] { inertia_matrix_jacobian_sum(model, data, q); }), 0) << model.name;
    EXPECT_EQ(allocations_of([&] { inertia_matrix_derivatives(model, data, q); }), 0) << model.name;
    EXPECT_EQ(allocations_of([&] { coriolis_matrix(model, data, q, qd); }), 0) << model.name;
    EXPECT_EQ(allocations_of([&] { coriolis_tensor_matrix(model, data, q); }), 0) << model.name;
    EXPECT_EQ(allocations_of([&] { regressor(model, data, q, qd, qdd); }), 0) << model.name;
    EXPECT_EQ(allocations_of([&] { momentum_regressors(model, data, q, qd); }), 0) << model.name;
    EXPECT_EQ(allocations_of([&] { forward_dynamics(model, data, q, qd, qdd); }), 0) << model.name;
    EXPECT_EQ(allocations_of([&] { kinetic_energy(model, data, q, qd); }), 0) << model.name;
    EXPECT_EQ(allocations_of([&] { potential_energy(model, data, q); }), 0) << model.name;
    FilteredRegressor filter(model, {10.0, 1e-3, {}});
    EXPECT_EQ(allocations_of([&] { filter.update(q, qd, qdd); }), 0) << model.name;
  }
}

TEST(NoAllocation, TheCounterSeesAllocations) {
#if !defined(NTVARM_COUNTS_ALLOCATIONS)
  GTEST_SKIP() << "allocation counting needs glibc";
#endif
  // Eigen's heap storage and operator new (through malloc) are both seen.
  EXPECT_GT(allocations_of([] {
              VectorXd v(100);
              v.setZero();
            }),
            0);
  EXPECT_GT(allocations_of([] {
              auto p = std::make_unique<int[]>(64);
              sink = p.get();
            }),
            0);
}

}  // namespace
}  // namespace ntvarm
