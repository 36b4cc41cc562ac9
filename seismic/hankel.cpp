#include "seismic/hankel.h"

#include <cmath>

namespace fourd::seismic {

namespace {

using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
constexpr double kEuler = 0.57721566490153286061;
constexpr double kSwitch = 12.0;

// J_n and Y_n (n = 0, 1) by the ascending series (A&S 9.1.10, 9.1.11), |z| < kSwitch.
void series(cd z, int n, cd& j, cd& y) {
  const cd h = 0.5 * z, q = -h * h;  // (-z^2 / 4)
  // sum_k q^k / (k! (n + k)!) and sum_k (psi(k + 1) + psi(n + k + 1)) q^k / (k! (n + k)!)
  cd term = n == 0 ? cd(1) : cd(1);  // k = 0: 1 / (0! n!) = 1 for n = 0, 1
  double psi_k = -kEuler, psi_nk = n == 0 ? -kEuler : 1 - kEuler;  // psi(1), psi(n + 1)
  cd s_j = term, s_y = (psi_k + psi_nk) * term;
  for (int k = 1; k < 200; ++k) {
    term *= q / (static_cast<double>(k) * (n + k));
    psi_k += 1.0 / k, psi_nk += 1.0 / (n + k);
    s_j += term;
    s_y += (psi_k + psi_nk) * term;
    if (std::abs(term) * (1 + std::abs(psi_k + psi_nk)) < 1e-17 * std::abs(s_j)) break;
  }
  const cd hn = n == 0 ? cd(1) : h;
  j = hn * s_j;
  y = (2 / kPi) * std::log(h) * j - (1 / kPi) * hn * s_y;
  if (n == 1) y -= 2.0 / (kPi * z);
}

// H_n^(2) by the asymptotic expansion (DLMF 10.17.4), summed to its smallest term.
cd asymptotic(cd z, int n) {
  const double mu = 4.0 * n * n;
  const cd w = z - 0.5 * n * kPi - 0.25 * kPi;
  cd term = 1, sum = 1;
  double last = 1;
  const cd step = cd(0, -1) / z;  // (-i) / z
  for (int k = 1; k < 60; ++k) {
    const double odd = 2.0 * k - 1;
    term *= step * ((mu - odd * odd) / (8.0 * k));
    const double mag = std::abs(term);
    if (mag > last) break;  // the expansion starts to diverge: stop at its smallest term
    sum += term;
    last = mag;
    if (mag < 1e-17) break;
  }
  return std::sqrt(2.0 / (kPi * z)) * std::exp(cd(0, -1) * w) * sum;
}

cd hankel2(cd z, int n) {
  if (std::abs(z) >= kSwitch) return asymptotic(z, n);
  cd j, y;
  series(z, n, j, y);
  return j - cd(0, 1) * y;
}

}  // namespace

std::complex<double> hankel2_0(std::complex<double> z) { return hankel2(z, 0); }
std::complex<double> hankel2_1(std::complex<double> z) { return hankel2(z, 1); }

}  // namespace fourd::seismic
