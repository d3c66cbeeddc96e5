// uml_guest_probe: what one system call and one timer wake-up cost where it
// runs (inside user-mode Linux in the vcan test). Prints one line the test
// quotes when the guest cannot hold the 3 ms cycle, so a timing failure names
// its measured cause:
//   probe: clock_gettime 24.1 us, getppid 23.9 us, 3 ms sleep wake-up p50 .. p99 .. max .. us
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <vector>

namespace {

long long now() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1000000000LL + t.tv_nsec;
}

}  // namespace

int main(int argc, char** argv) {
  const int cycles = argc > 1 ? std::atoi(argv[1]) : 300;
  if (cycles < 10 || cycles > 100000) {
    std::fprintf(stderr, "usage: uml_guest_probe [CYCLES, 10..100000]\n");
    return 2;
  }
  constexpr int kCalls = 500;
  const long long t0 = now();
  for (int i = 0; i < kCalls; ++i) now();
  const long long t1 = now();
  for (int i = 0; i < kCalls; ++i) syscall(SYS_getppid);
  const long long t2 = now();
  constexpr long long kPeriod = 3'000'000;
  std::vector<long long> late(static_cast<std::size_t>(cycles));
  long long next = now() + kPeriod;
  for (auto& l : late) {
    const timespec ts{static_cast<time_t>(next / 1'000'000'000),
                      static_cast<long>(next % 1'000'000'000)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    const long long woke = now();
    l = woke - next;
    next += kPeriod;
    while (next <= woke) next += kPeriod;  // stay on the grid
  }
  std::sort(late.begin(), late.end());
  const auto at = [&](double q) {
    return static_cast<double>(
               late[static_cast<std::size_t>(q * static_cast<double>(late.size() - 1))]) *
           1e-3;
  };
  std::printf(
      "probe: clock_gettime %.1f us, getppid %.1f us, 3 ms sleep wake-up p50 %.1f us p99 %.1f us "
      "max %.1f us (%d cycles)\n",
      static_cast<double>(t1 - t0) * 1e-3 / kCalls, static_cast<double>(t2 - t1) * 1e-3 / kCalls,
      at(0.5), at(0.99), at(1.0), cycles);
  return 0;
}
