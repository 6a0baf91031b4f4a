// How long a cache line takes to go from one core to another and back: two threads, each pinned
// to its own core, hand a counter to each other through one atomic. On the shared 2-core machines
// this project is benchmarked on the figure moves between about 100 ns and 300 to 400 ns from
// one minute to the next (the two cores nearer to or farther from each other, it seems), and
// every two-thread figure of a solver that shares memory between its threads moves with it;
// separate processes, such as LIGGGHTS's MPI ranks, far less. dem_vs_liggghts.sh prints it
// beside its rows. Usage: core_round_trip [CORE_A CORE_B] (default 0 1). Out: the median of
// five runs of 100,000 round trips, in ns.
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace {

bool pin(int core) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(core, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

double round_trip_ns(int a, int b, int n) {
  alignas(64) std::atomic<int> token{0};
  bool pinned_b = true;
  std::thread other([&] {
    pinned_b = pin(b);
    for (int i = 0; i < n; ++i) {
      while (token.load(std::memory_order_acquire) != 2 * i + 1) {
      }
      token.store(2 * i + 2, std::memory_order_release);
    }
  });
  const bool pinned_a = pin(a);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    token.store(2 * i + 1, std::memory_order_release);
    while (token.load(std::memory_order_acquire) != 2 * i + 2) {
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  other.join();
  if (!pinned_a || !pinned_b) return -1;
  return 1e9 * s / n;
}

}  // namespace

int main(int argc, char** argv) {
  const int a = argc > 2 ? std::atoi(argv[1]) : 0, b = argc > 2 ? std::atoi(argv[2]) : 1;
  if (a == b || a < 0 || b < 0 ||
      static_cast<unsigned>(std::max(a, b)) >= std::thread::hardware_concurrency()) {
    std::fprintf(stderr,
                 "error: cores %d and %d: need two different cores of this machine (hint: "
                 "core_round_trip 0 1)\n",
                 a, b);
    return 2;
  }
  std::array<double, 5> t{};
  for (double& x : t) {
    x = round_trip_ns(a, b, 100000);
    if (x < 0) {
      std::fprintf(stderr,
                   "error: cores %d and %d: could not pin a thread to them (hint: run outside a "
                   "restricted cpuset)\n",
                   a, b);
      return 2;
    }
  }
  std::sort(t.begin(), t.end());
  std::printf("%.0f\n", t[2]);
}
