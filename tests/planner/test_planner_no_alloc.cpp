// No planner solve allocates: counting hooks on operator new and malloc around a batch of
// solves (float and double, margin on and off) must find zero.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <dlfcn.h>
#include <new>

#include "fmp/planner_instances.hpp"

namespace {
std::atomic<long> g_allocations{0}, g_news{0}, g_mallocs{0};
std::atomic<bool> g_counting{false};
void count(std::atomic<long>& kind) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1);
    kind.fetch_add(1);
  }
}
}  // namespace

#pragma GCC diagnostic ignored "-Wmismatched-new-delete"  // our operator new is malloc

void* operator new(std::size_t n) {
  count(g_news);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  count(g_news);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

// malloc itself, through the dynamic linker (glibc's __libc_malloc would do too).
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* malloc(std::size_t n) {
  count(g_mallocs);
  return __libc_malloc(n);
}

template <typename S>
long allocations_during_solves() {
  static fmp::FootstepPlanner<S, 4> planner;  // static: the workspace is large
  fmp::PlannerSettings<S> s;
  using V = Eigen::Matrix<S, 2, 1>;
  fmp::Plan<S, 4> p;
  g_allocations = 0;
  g_counting = true;
  for (bool margin : {true, false}) {
    s.margin_constraints = margin;
    REQUIRE(planner.setup(s) == fmp::Status::solved);
    // Whatever the verdicts, no path may allocate: the statuses are not what this test checks.
    for (int k = 0; k < 8; ++k) {
      static_cast<void>(planner.plan(V(S(1.0) + S(0.02) * S(k), S(-0.4) + S(0.1) * S(k)), V(S(1.05), S(0.5)), p));
      static_cast<void>(planner.replan(p.states.col(1), V(S(1.05), S(0.5)), p));
    }
    static_cast<void>(planner.plan(V(S(0.82), S(0)), V(S(1.05), S(0)), p));  // the elastic path
  }
  g_counting = false;
  return g_allocations.load();
}

TEST_CASE("the hooks see allocations (self-check)", "[planner][alloc]") {
  g_news = g_mallocs = 0;
  g_counting = true;
  void* p = std::malloc(16);
  int* q = new int(3);  // operator new is counted, and so is the malloc beneath it
  g_counting = false;
  std::free(p);
  delete q;
  CHECK(g_news.load() == 1);
  CHECK(g_mallocs.load() == 2);
}

TEST_CASE("planner solves never allocate (double)", "[planner][alloc]") { CHECK(allocations_during_solves<double>() == 0); }
TEST_CASE("planner solves never allocate (float)", "[planner][alloc]") { CHECK(allocations_during_solves<float>() == 0); }
