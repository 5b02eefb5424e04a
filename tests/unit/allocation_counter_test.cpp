#include <gtest/gtest.h>

#include <cstdlib>
#include <new>
#include <random>

#include "allocation_counter.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "test_helpers.hpp"

namespace pickplace::test {
std::atomic<long>& allocationCount() {
  static std::atomic<long> count{0};
  return count;
}
std::atomic<bool>& countingAllocations() {
  static std::atomic<bool> on{false};
  return on;
}
}  // namespace pickplace::test

// operator new is replaced by malloc and delete by free, which GCC's inliner cannot pair up.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  if (pickplace::test::countingAllocations()) ++pickplace::test::allocationCount();
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// Every form that frees memory is replaced with the one that takes it: a partial replacement
// pairs the sanitizer's nothrow new (std::stable_sort's buffer) with our free.
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (pickplace::test::countingAllocations()) ++pickplace::test::allocationCount();
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size) {
  return ::operator new(size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return ::operator new(size, tag);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}

namespace pickplace {
namespace {

TEST(AllocationCounter, SeesAnAllocation) {
  test::ScopedAllocationCount counter;
  // The pointer escapes through a volatile, so the compiler cannot elide the pair.
  static void* volatile escaped = nullptr;
  escaped = ::operator new(64);
  ::operator delete(escaped);
  EXPECT_EQ(counter.count(), 1);
}

TEST(Allocation, FkLinkFramesAndJacobianDoNotAllocate) {
  const RobotModel model = test::robot("seed6r");
  std::mt19937_64 rng(1);
  const JointVector q = test::randomConfiguration(model, rng);
  LinkFrames frames;
  test::ScopedAllocationCount counter;
  Pose X = forwardKinematics(model, q);
  computeLinkFrames(model, q, frames);
  Jacobian J = jacobian(frames);
  const double w = manipulability(J);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GT(X.translation().norm() + w, 0.0);
}

}  // namespace
}  // namespace pickplace
