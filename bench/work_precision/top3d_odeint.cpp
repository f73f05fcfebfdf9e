// The 3-D top (Bog2) of examples/top-3d.toml integrated over [0, XEND] by Boost.Odeint's
// controlled runge_kutta_fehlberg78 or runge_kutta_dopri5 (its default error checker: the
// largest |err_i| / (atol + rtol (|y_i| + h |y'_i|))). Usage: top3d_odeint METHOD RTOL ATOL XEND
// with METHOD = rkf78 or dopri5. Prints the final packed state (the packing of dressing's top:
// Omega_12, Omega_13, Omega_23, P_11, P_12, P_13, P_22, P_23, P_33) on one line, then the
// accepted steps, the rejected steps, the right-hand sides and the integration time in seconds.
//
// Compiled with -DTOP3D_QUAD the arithmetic is boost::multiprecision::float128 (the
// cross-check of the quad-precision reference in bench/work_precision.py).
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <boost/numeric/odeint.hpp>
#ifdef TOP3D_QUAD
#include <boost/multiprecision/float128.hpp>
typedef boost::multiprecision::float128 real;
// odeint looks for the scalar type down the chain of nested value_type's, which float128
// (a multiprecision number with a backend value_type) would lead astray: stop it there.
namespace boost { namespace numeric { namespace odeint { namespace detail {
template <> struct extract_value_type<real, void> { typedef real type; };
} } } }
#else
typedef double real;
#endif

static real parse(const char *s) {
#ifdef TOP3D_QUAD
  return real(s);
#else
  return std::strtod(s, nullptr);
#endif
}

typedef std::array<real, 9> state;
static unsigned long n_rhs = 0;

// (Bog2) with J = diag(1, 2, 3): M = J Omega + Omega J, M' = [M, Omega] - [P, J],
// P' = [P, Omega], on the packed coordinates, with the same formulas and order of operations
// as dressing's fixed-size right-hand side (crates/dressing/src/top.rs).
static void top_rhs(const state &y, state &dy, real /*x*/) {
  constexpr int d = 3;
  const real jj[d] = {1, 2, 3};
  real om[d][d], p[d][d], m[d][d];
  int n = 0;
  for (int i = 0; i < d; ++i) {
    om[i][i] = 0;
    for (int k = i + 1; k < d; ++k, ++n) {
      om[i][k] = y[n];
      om[k][i] = -y[n];
    }
  }
  for (int i = 0; i < d; ++i)
    for (int k = i; k < d; ++k, ++n) {
      p[i][k] = y[n];
      p[k][i] = y[n];
    }
  for (int i = 0; i < d; ++i)
    for (int k = 0; k < d; ++k) m[i][k] = (jj[i] + jj[k]) * om[i][k];
  n = 0;
  for (int i = 0; i < d; ++i)
    for (int k = i + 1; k < d; ++k, ++n) {
      real s = 0;
      for (int l = 0; l < d; ++l) s += m[i][l] * om[l][k];
      for (int l = 0; l < d; ++l) s -= om[i][l] * m[l][k];
      dy[n] = (s - p[i][k] * (jj[k] - jj[i])) / (jj[i] + jj[k]);
    }
  for (int i = 0; i < d; ++i)
    for (int k = i; k < d; ++k, ++n) {
      real s = 0;
      for (int l = 0; l < d; ++l) s += p[i][l] * om[l][k];
      for (int l = 0; l < d; ++l) s -= om[i][l] * p[l][k];
      dy[n] = s;
    }
  ++n_rhs;
}

// The loop of odeint's integrate_adaptive for a controlled stepper (the last step cut to end
// at XEND), counting the rejected trials as well.
template <class Stepper>
static void run(Stepper st, state &y, real xend, unsigned long &acc, unsigned long &rej) {
  real x = 0, h = real(1) / 100;
  while (x < xend) {
    if (x + h > xend) h = xend - x;
    if (st.try_step(top_rhs, y, x, h) == boost::numeric::odeint::success)
      ++acc;
    else
      ++rej;
  }
}

int main(int argc, char **argv) {
  using namespace boost::numeric::odeint;
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s rkf78|dopri5 RTOL ATOL XEND\n", argv[0]);
    return 2;
  }
  const real rtol = parse(argv[2]), atol = parse(argv[3]), xend = parse(argv[4]);
  state y = {0, 1, 1, 8, 1, 2, 0, 1, -8};
  unsigned long acc = 0, rej = 0;
  auto t0 = std::chrono::steady_clock::now();
  if (!std::strcmp(argv[1], "rkf78"))
    run(make_controlled(atol, rtol, runge_kutta_fehlberg78<state, real>()), y, xend, acc, rej);
  else if (!std::strcmp(argv[1], "dopri5"))
    run(make_controlled(atol, rtol, runge_kutta_dopri5<state, real>()), y, xend, acc, rej);
  else {
    std::fprintf(stderr, "unknown method %s\n", argv[1]);
    return 2;
  }
  auto t1 = std::chrono::steady_clock::now();
  std::cout << std::scientific << std::setprecision(34);
  for (const real &v : y) std::cout << ' ' << v;
  std::cout << '\n'
            << acc << ' ' << rej << ' ' << n_rhs << ' ' << std::setprecision(5)
            << std::chrono::duration<double>(t1 - t0).count() << '\n';
  return 0;
}
