// `wetsim bench floor`: what the a = 1/2 pair law's arithmetic alone costs on this CPU, the
// floor under either pair kernel (issue 13's account of its speed targets). Each interacting
// pair needs r = sqrt(r^2), the force C sqrt(sigma - r) and the division by r; a lane group of
// the full kernel also gathers the partners' x and y. Timed on independent data held in L1
// (throughput, not latency), per scalar pair and per 8-lane AVX-512 group. Prints a table.
#pragma once

namespace wetsim {

struct ArithmeticFloorOptions {
  double seconds = 0.5;  // per measurement
  int repeats = 3;       // each measurement this many times, taking turns; the best is printed
};

int arithmetic_floor(const ArithmeticFloorOptions& opt);

namespace floor_kernels {
// The law's constants in every loop: about a small-large pair of the run's C = 100
// (C_ij = 35) at a contact distance the r^2 values in (0.8, 1) all overlap.
inline constexpr double kSigma = 1.05, kC = 35.0;

// Each returns a sum of what it computed (so that nothing is optimised away) after `reps`
// passes over `groups` groups of 8 lanes. r2 holds 8 * groups values in (0.8, 1); partner
// 8 * groups indices into x, y.
double scalar_law(const double* r2, int groups, long reps);
double avx512_law(const double* r2, int groups, long reps);
double avx512_gathers(const int* partner, const double* x, const double* y, int groups, long reps);
// interleaved: two groups per iteration, each into its own accumulators (independent chains);
// lanes: the gathers load the first `lanes` of 8 (the others keep the row's own x, y).
double avx512_gathers_and_law(const int* partner, const double* x, const double* y, int groups,
                              long reps, bool interleaved, int lanes);
}  // namespace floor_kernels

}  // namespace wetsim
