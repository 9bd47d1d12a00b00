// Wendland C2 kernel (Wendland 1995), support 2h. Inline functions of plain values for the
// hot loops; the gradient is returned as the scalar F(r) = (dW/dr)/r so that
// ∇_i W_ij = F(r_ij) r_ij with r_ij = r_i - r_j, and no square root is needed for F.
#pragma once

#include <numbers>

#include "sph/vec.hpp"

namespace sph {

struct WendlandC2 {
  static_assert(kDim == 2, "normalisation below is the 2D one; 3D uses 21/(16 pi h^3)");

  WendlandC2() : WendlandC2(1.0) {}
  explicit WendlandC2(double smoothing_length)
      : h(smoothing_length),
        inv_h(1.0 / smoothing_length),
        support(2.0 * smoothing_length),
        support2(4.0 * smoothing_length * smoothing_length),
        w_norm(7.0 / (4.0 * std::numbers::pi * smoothing_length * smoothing_length)),
        f_norm(-35.0 / (4.0 * std::numbers::pi * smoothing_length * smoothing_length *
                        smoothing_length * smoothing_length)) {}

  double h;
  double inv_h;
  double support;   // 2h
  double support2;  // (2h)^2
  double w_norm;    // 7/(4 pi h^2)
  double f_norm;    // -35/(4 pi h^4)

  // The kernel in its own variables, q = r/h and t = 1 - q/2 (both inside the support): the
  // pair view (pair_view.hpp) evaluates these once per pair, and w(), dw() and f() below are
  // written on them, so the kernel's formula lives here alone.
  double t_of(double r) const { return 1.0 - 0.5 * r * inv_h; }
  // W = 7/(4 pi h^2) t^4 (2q + 1).
  double w_at(double q, double t) const {
    const double t2 = t * t;
    return w_norm * t2 * t2 * (2.0 * q + 1.0);
  }
  // F = (dW/dr)/r = -35/(4 pi h^4) t^3.
  double f_at(double t) const { return f_norm * t * t * t; }

  // W(r), q = r/h in [0, 2].
  double w(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    return w_at(q, 1.0 - 0.5 * q);
  }

  // dW/dr = F(r) r = -35/(4 pi h^3) q (1 - q/2)^3.
  double dw(double r) const { return f(r) * r; }

  // ⟨r²⟩ = ∫ r² W dA = 5h²/9: the kernel's second moment, which sets the smoothing error of its
  // operators (∇² of Morris: -k²(1 - k²⟨r²⟩/8) on a Fourier mode; README, Known limitations).
  double second_moment() const { return 5.0 / 9.0 * h * h; }

  // F(r) = (dW/dr)/r; zero outside the support.
  double f(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    return f_at(1.0 - 0.5 * q);
  }
};

}  // namespace sph
