// Per-call speed of Pinocchio's C++ dynamics on the M-16iB, the reference for the
// ratios of docs/benchmarks.md. Built and run by
// scripts/bench-pinocchio.sh (see benches/pinocchio/README.md); by hand:
//
//   bench URDF [--states N] [--runs R]
//
// URDF is the file written by `m16ib urdf --mass 2`. It is loaded with
// pinocchio::urdf::buildModel (fixed base; the fixed joint to tool0 and its point
// mass are merged into link_6 by the parser, so nq = nv = 6).
//
// States: N (default 1000) states drawn once before any timing from a 64-bit
// Mersenne Twister (std::mt19937_64, seed 20240616, whose output sequence the C++
// standard fixes). Each raw 64-bit draw x becomes u = (x >> 11) * 2^-53, uniform in
// [0, 1), and then lo + (hi - lo) * u, so every coordinate is independent and
// uniform: q_i in [-pi, pi) rad, v_i in [-2, 2) rad/s, a_i in [-5, 5) rad/s^2 and
// tau_i in [-5, 5) N m. The draws are made per state in the order q, v, a, tau,
// each joint 1..6. The mapping is written out here rather than left to
// std::uniform_real_distribution, whose results differ between standard
// libraries, so the states are the same with any compiler.
//
// Timing: for each algorithm, one untimed warm-up pass over all states, then R
// (default 5) timed passes over all N states with std::chrono::steady_clock; the
// figure printed is the best pass divided by N, in ns per call (after it, as a
// comment, the slowest pass and the best pass by this thread's CPU time). Every call adds one
// coefficient of its output to an accumulator that is written to a volatile sink
// at the end, so no call can be dropped by the optimiser (the calls write into
// `data`, which is read afterwards as well).
//
// Algorithms are called as Pinocchio users call them, with the default arguments
// (crba and aba in their default Convention::LOCAL; crba fills only the upper
// triangle of data.M, so `crba+symmetrize` also copies it into the lower one).
//
// Build modes (the script builds both): by default the algorithms are compiled from
// Pinocchio's headers into this file, with this file's flags (-O3 -march=native).
// With -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION, as CMake's pinocchio::pinocchio
// target sets it, calls go to the instantiations precompiled in the wheel's
// libpinocchio_default.so (built for generic x86-64); lines then start with
// `pinocchio-prebuilt` instead of `pinocchio`.
//
// Either way the script compiles with EIGEN_MAX_ALIGN_BYTES=16 and
// EIGEN_MALLOC_ALREADY_ALIGNED=1, the wheel's SSE2 alignment: the parser in
// libpinocchio_parsers.so fills the Model that this file then copies and frees,
// and Eigen's default for AVX-512 (64-byte aligned heap blocks) would free the
// library's plain-malloc blocks as its own and crash.
//
// Output: one line `pinocchio <name> <ns per call>` per algorithm; every other
// line starts with `# `: the Pinocchio version, the model, the states used, and as
// checks the gravity torques at q = 0 and aba(rnea(a)) = a on the first state.

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <limits>
#include <random>
#include <string>

namespace
{
  volatile double g_sink = 0.0;

  struct States
  {
    Eigen::MatrixXd q, v, a, tau; // one state per column
  };

  States draw_states(int n, int nv, std::uint64_t seed)
  {
    std::mt19937_64 gen(seed);
    auto uniform = [&gen](double lo, double hi) {
      const double u = static_cast<double>(gen() >> 11) * 0x1.0p-53;
      return lo + (hi - lo) * u;
    };
    States s{Eigen::MatrixXd(nv, n), Eigen::MatrixXd(nv, n), Eigen::MatrixXd(nv, n),
             Eigen::MatrixXd(nv, n)};
    for (int k = 0; k < n; ++k)
    {
      for (int i = 0; i < nv; ++i)
        s.q(i, k) = uniform(-M_PI, M_PI);
      for (int i = 0; i < nv; ++i)
        s.v(i, k) = uniform(-2.0, 2.0);
      for (int i = 0; i < nv; ++i)
        s.a(i, k) = uniform(-5.0, 5.0);
      for (int i = 0; i < nv; ++i)
        s.tau(i, k) = uniform(-5.0, 5.0);
    }
    return s;
  }

  double thread_cpu_ns()
  {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
  }

  struct Timing
  {
    double best = std::numeric_limits<double>::infinity(); // steady_clock, ns per call
    double worst = 0.0;                                     // steady_clock, ns per call
    double cpu_best = std::numeric_limits<double>::infinity(); // this thread's CPU time
  };

  // `runs` timed passes of call(k) over k = 0 .. n-1, after one untimed pass; ns per
  // call. call(k) returns one coefficient of its output.
  template<typename Call>
  Timing time_per_call(int n, int runs, Call && call)
  {
    double acc = 0.0;
    for (int k = 0; k < n; ++k)
      acc += call(k);
    Timing t;
    for (int r = 0; r < runs; ++r)
    {
      const double c0 = thread_cpu_ns();
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < n; ++k)
        acc += call(k);
      const auto t1 = std::chrono::steady_clock::now();
      const double c1 = thread_cpu_ns();
      const double wall = std::chrono::duration<double, std::nano>(t1 - t0).count() / n;
      t.best = std::min(t.best, wall);
      t.worst = std::max(t.worst, wall);
      t.cpu_best = std::min(t.cpu_best, (c1 - c0) / n);
    }
    g_sink = g_sink + acc;
    return t;
  }

  // `LABEL NAME NS`: the best pass by steady_clock. After `#`, for judging the noise
  // on a shared machine: the slowest pass, and the best pass by the thread's CPU time
  // (which leaves out the time the thread was not running).
  void print(const char * label, const char * name, const Timing & t)
  {
    std::printf(
      "%s %s %.1f   # worst pass %.1f, best CPU time %.1f\n", label, name, t.best, t.worst,
      t.cpu_best);
  }

  [[noreturn]] void usage(const char * argv0)
  {
    std::fprintf(stderr, "usage: %s URDF [--states N] [--runs R]\n", argv0);
    std::exit(2);
  }
} // namespace

int main(int argc, char ** argv)
{
  if (argc < 2)
    usage(argv[0]);
  const std::string urdf = argv[1];
  int n = 1000;
  int runs = 5;
  for (int i = 2; i < argc; ++i)
  {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--states") == 0 && has_value)
      n = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--runs") == 0 && has_value)
      runs = std::atoi(argv[++i]);
    else
      usage(argv[0]);
  }
  if (n < 1 || runs < 1)
    usage(argv[0]);

  pinocchio::Model model;
  try
  {
    pinocchio::urdf::buildModel(urdf, model); // fixed base: no root joint given
  }
  catch (const std::exception & e)
  {
    std::fprintf(stderr, "cannot load %s: %s\n", urdf.c_str(), e.what());
    return 1;
  }
  pinocchio::Data data(model);
  if (model.nq != 6 || model.nv != 6)
  {
    std::fprintf(stderr, "expected a 6-joint arm, got nq=%d nv=%d\n", model.nq, model.nv);
    return 1;
  }

  const std::uint64_t seed = 20240616;
  const States s = draw_states(n, model.nv, seed);

#ifdef PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION
  const char * const label = "pinocchio-prebuilt";
  const char * const how = "algorithms precompiled in the wheel's libpinocchio_default.so";
#else
  const char * const label = "pinocchio";
  const char * const how = "algorithms compiled from the headers with this file's flags";
#endif
  std::printf("# %s: Pinocchio %s, %s\n", label, PINOCCHIO_VERSION, how);
  std::printf(
    "# model %s: nq=%d nv=%d, total mass %.6g kg\n", model.name.c_str(), model.nq, model.nv,
    [&] {
      double m = 0;
      for (const auto & I : model.inertias)
        m += I.mass();
      return m;
    }());
  std::printf(
    "# states: %d (mt19937_64 seed %llu; q in [-pi,pi), v in [-2,2), a and tau in [-5,5)), "
    "best of %d passes\n",
    n, static_cast<unsigned long long>(seed), runs);

  const Timing t_rnea = time_per_call(n, runs, [&](int k) {
    return pinocchio::rnea(model, data, s.q.col(k), s.v.col(k), s.a.col(k))(0);
  });
  const Timing t_crba = time_per_call(n, runs, [&](int k) {
    return pinocchio::crba(model, data, s.q.col(k))(0, 5);
  });
  const Timing t_crba_sym = time_per_call(n, runs, [&](int k) {
    pinocchio::crba(model, data, s.q.col(k));
    data.M.triangularView<Eigen::StrictlyLower>() =
      data.M.transpose().triangularView<Eigen::StrictlyLower>();
    return data.M(5, 0);
  });
  const Timing t_aba = time_per_call(n, runs, [&](int k) {
    return pinocchio::aba(model, data, s.q.col(k), s.v.col(k), s.tau.col(k))(5);
  });
  const Timing t_nle = time_per_call(n, runs, [&](int k) {
    return pinocchio::nonLinearEffects(model, data, s.q.col(k), s.v.col(k))(0);
  });
  const Timing t_grav = time_per_call(n, runs, [&](int k) {
    return pinocchio::computeGeneralizedGravity(model, data, s.q.col(k))(1);
  });

  print(label, "rnea", t_rnea);
  print(label, "crba", t_crba);
  print(label, "crba+symmetrize", t_crba_sym);
  print(label, "aba", t_aba);
  print(label, "nonLinearEffects", t_nle);
  print(label, "computeGeneralizedGravity", t_grav);

  // Sanity check: gravity torques at q = 0 (N m), to compare with m16ib's.
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.nq);
  const Eigen::VectorXd g0 = pinocchio::computeGeneralizedGravity(model, data, q0);
  std::printf("# gravity torques at q = 0 (N m):");
  for (int i = 0; i < model.nv; ++i)
    std::printf(" %.12g", g0(i));
  std::printf("\n");

  // Cross-check of the timed algorithms on the first state: aba inverts rnea.
  const Eigen::VectorXd tau0 = pinocchio::rnea(model, data, s.q.col(0), s.v.col(0), s.a.col(0));
  const Eigen::VectorXd a_back = pinocchio::aba(model, data, s.q.col(0), s.v.col(0), tau0);
  std::printf(
    "# check: |aba(rnea(a)) - a|_inf = %.3g on state 0 (sink %.3g)\n",
    (a_back - s.a.col(0)).cwiseAbs().maxCoeff(), static_cast<double>(g_sink));
  return 0;
}
