// The A/B comparison's driver (see scripts/ab_tracker.sh): both versions of the tracker run the
// same scene in one process, one cycle of each per frame, in alternating order, so that both see
// the same state of a shared, noisy host. Prints each side's mean cycle time, their ratio, the
// median of the per-frame ratios, and each side's ratio to the stream baseline in the same run.
#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

extern "C" {
void ab_setup_a();
void ab_setup_b();
double ab_step_a(int k, std::size_t* particles);
double ab_step_b(int k, std::size_t* particles);
double ab_stream_a(std::size_t n);
}

int main(int argc, char** argv) {
  const int cycles = argc > 1 ? std::atoi(argv[1]) : 400;
  if (cycles <= 0) {
    std::fprintf(stderr, "tracker_ab: the number of cycles must be positive, got '%s'\n", argv[1]);
    return 2;
  }
  constexpr int kWarmUp = 40;  // one pass of the sequence, as the benchmarks do
  ab_setup_a();
  ab_setup_b();
  std::size_t n_a = 0, n_b = 0;
  for (int k = 0; k < kWarmUp; ++k) {
    ab_step_a(k, &n_a);
    ab_step_b(k, &n_b);
  }
  double time_a = 0, time_b = 0, stream = 0, particles_a = 0, particles_b = 0;
  std::vector<double> ratios;
  for (int k = kWarmUp; k < kWarmUp + cycles; ++k) {
    double a = 0, b = 0;
    if (k % 2 == 0) {
      a = ab_step_a(k, &n_a);
      b = ab_step_b(k, &n_b);
    } else {
      b = ab_step_b(k, &n_b);
      a = ab_step_a(k, &n_a);
    }
    time_a += a;
    time_b += b;
    particles_a += static_cast<double>(n_a);
    particles_b += static_cast<double>(n_b);
    stream += ab_stream_a(n_a);
    ratios.push_back(b / a);
  }
  std::sort(ratios.begin(), ratios.end());
  const double n = cycles;
  std::printf("A: %.3f ms per cycle, %.0f particles, %.1fx the stream baseline\n", time_a / n, particles_a / n,
              time_a / stream);
  std::printf("B: %.3f ms per cycle, %.0f particles, %.1fx the stream baseline\n", time_b / n, particles_b / n,
              time_b / stream);
  std::printf("B/A: %.3f (means), %.3f (median of the per-frame ratios); stream baseline %.3f ms\n", time_b / time_a,
              ratios[ratios.size() / 2], stream / n);
  return 0;
}
