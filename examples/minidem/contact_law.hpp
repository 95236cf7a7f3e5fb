// Hertz–Mindlin no-slip contact law of the reference engine (SPEC §13), as stateless functions.
//
// For bodies i, j with 1/E* = Σ(1 − ν²)/E, 1/G* = Σ 2(2 − ν)(1 + ν)/E, 1/R* = Σ 1/R,
// 1/m* = Σ 1/m (a wall: R, m → ∞), overlap δ > 0 and tangential displacement δ_t:
//   F_n  = (4/3) E* √R* δ^(3/2),            S_n = 2 E* √(R* δ)
//   F_nd = −2 √(5/6) β √(S_n m*) v_n,        β = ln e / √(ln² e + π²)
//   F_t  = −S_t δ_t − 2 √(5/6) β' √(S_t m*) v_t,   S_t = 8 G* √(R* δ),   |F_t| ≤ μ F_n
// The normal force may be slightly tensile at the end of unloading (damping ∝ δ^(1/4) v_n); that
// is what makes the restitution exactly e, independent of the impact speed (SPEC §13).
//
// Dissipated energy (SPEC §13): per step, the trapezoidal rule on the step's relative
// contact-point displacement Δx = v_rel(t + dt/2)·dt — the displacement velocity Verlet actually
// makes — of the normal damping force (E_norm) and of the whole tangential force (E_tang: damping,
// friction, and the work the Mindlin spring does not give back because S_t changes with δ). Over
// a whole contact E_norm + E_tang is then the kinetic energy lost, to the integrator's O(dt²).
//
// Placement overlap (SPEC §9): a contact that begins deeper than one step of approach explains
// (fragments placed inside their parent, against siblings, neighbours and walls alike) may start
// from that overlap as a baseline δ0: the force then acts on δ − δ0, and δ0 follows δ down as
// the bodies separate. Inserting fragments then creates no elastic energy.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace minidem {

using vec3 = Eigen::Vector3d;

/// Elastic constants of a body.
struct elastic_constants {
  double youngs_modulus; // Pa, E
  double poisson_ratio;  // -, ν
};

namespace contact_law {

/// E* of two bodies (SPEC §13).
[[nodiscard]] inline double effective_modulus(const elastic_constants& a,
                                              const elastic_constants& b) {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

/// G* of two bodies (SPEC §13).
[[nodiscard]] inline double effective_shear_modulus(const elastic_constants& a,
                                                    const elastic_constants& b) {
  const auto term = [](const elastic_constants& c) {
    return 2.0 * (2.0 - c.poisson_ratio) * (1.0 + c.poisson_ratio) / c.youngs_modulus;
  };
  return 1.0 / (term(a) + term(b));
}

/// β = ln e / √(ln² e + π²) for a restitution e ∈ (0, 1]; β ≤ 0 (SPEC §13).
[[nodiscard]] inline double damping_ratio(double restitution) {
  const double l = std::log(restitution);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

/// Rayleigh time T_R = π R √(ρ/G) / (0.1631 ν + 0.8766), G = E/(2(1 + ν)) (SPEC §13).
[[nodiscard]] inline double rayleigh_time(double radius, double density,
                                          const elastic_constants& c) {
  const double g = c.youngs_modulus / (2.0 * (1.0 + c.poisson_ratio));
  return std::numbers::pi * radius * std::sqrt(density / g) / (0.1631 * c.poisson_ratio + 0.8766);
}

/// Constants of one kind of interaction (a pair of materials, or a material and a body).
struct pair_constants {
  double e_star;               // Pa, E*
  double g_star;               // Pa, G*
  double damping;              // -, −2 √(5/6) β ≥ 0
  double friction;             // -, μ
  double root_stiffness_ratio; // -, √(S_t/S_n) = √(4 G*/E*)

  static pair_constants make(const elastic_constants& a, const elastic_constants& b,
                             double restitution, double friction) {
    const double e_star = effective_modulus(a, b), g_star = effective_shear_modulus(a, b);
    return {e_star, g_star, -2.0 * std::sqrt(5.0 / 6.0) * damping_ratio(restitution), friction,
            std::sqrt(4.0 * g_star / e_star)};
  }
};

/// What a contact remembers between steps.
struct history {
  vec3 tangential_displacement = vec3::Zero(); // m, δ_t
  vec3 normal_damping_force = vec3::Zero();    // N, F_nd·n of the last step (for the trapezoid)
  vec3 tangential_force = vec3::Zero();        // N, F_t of the last step
  double e_norm = 0.0;                         // J, normal dissipated energy so far
  double e_tang = 0.0;                         // J, tangential dissipated energy so far
  double overlap = 0.0;                        // m, δ of the last step
  double baseline = 0.0;                       // m, δ0 of a contact that began overlapped
  bool touching = false;
};

/// The result of one evaluation: the force on body i (−force on j) and the normal force.
struct result {
  vec3 force;          // N, on i
  double normal_force; // N, (F_n + F_nd)·scale, along n
};

/// One step of a contact: `n` points from j to i, `v_rel` is the velocity of i's contact point
/// relative to j's at t + dt/2, `scale` multiplies the normal force (SPEC §9 siblings), with
/// `baseline` a contact that begins overlapped starts from that overlap (see above). Updates the
/// history (and its energies); when `overlap` ≤ 0 the contact is open and the history is reset
/// except for the energies, which take their last trapezoid.
[[gnu::always_inline]] inline result evaluate(const pair_constants& c, double r_star, double m_star,
                                              double overlap, const vec3& n, const vec3& v_rel,
                                              double dt, double scale, history& h,
                                              bool baseline = false) {
  const vec3 dx = v_rel * dt;
  if (overlap <= 0.0) {
    if (h.touching) {
      h.e_norm -= 0.5 * h.normal_damping_force.dot(dx);
      h.e_tang -= 0.5 * h.tangential_force.dot(dx);
    }
    h.tangential_displacement.setZero();
    h.normal_damping_force.setZero();
    h.tangential_force.setZero();
    h.overlap = h.baseline = 0.0;
    h.touching = false;
    return {vec3::Zero(), 0.0};
  }
  const double v_n = v_rel.dot(n);
  if (!h.touching && baseline)
    h.baseline = std::max(0.0, overlap + std::min(0.0, v_n) * dt); // beyond one step's approach
  h.baseline = std::min(h.baseline, overlap);
  const double delta = overlap - h.baseline; // δ − δ0, what the force acts on
  const double root = std::sqrt(r_star * delta);
  const double s_n = 2.0 * c.e_star * root; // N/m
  const double s_t = 8.0 * c.g_star * root; // N/m
  const vec3 v_t = v_rel - v_n * n;

  const double f_elastic = (2.0 / 3.0) * s_n * delta * scale; // (4/3) E* √R* δ^(3/2)
  const double root_n = std::sqrt(s_n * m_star);
  const double f_damping = -c.damping * root_n * v_n * scale;
  const double f_n = f_elastic + f_damping;

  // δ_t: rotated into the current tangent plane (magnitude kept), then advanced by v_t dt.
  vec3 d_t = h.tangential_displacement;
  const double old_norm2 = d_t.squaredNorm();
  if (old_norm2 > 0.0) {
    d_t -= n.dot(d_t) * n;
    const double new_norm2 = d_t.squaredNorm();
    if (new_norm2 > 0.0)
      d_t *= std::sqrt(old_norm2 / new_norm2);
  }
  d_t += v_t * dt;
  const double c_t =
      c.damping * c.root_stiffness_ratio * root_n; // √(S_t m*) = √(S_t/S_n)·√(S_n m*)
  vec3 f_t = -s_t * d_t - c_t * v_t;
  const double limit = c.friction * std::max(f_n, 0.0);
  // Sliding: F_t at the Coulomb limit, δ_t rescaled to match. Computed without branches: in a
  // dense bed sliding and sticking contacts follow each other in no predictable order.
  const double f_t_norm2 = f_t.squaredNorm();
  const bool sliding = f_t_norm2 > limit * limit;
  f_t *= sliding ? limit / std::sqrt(f_t_norm2) : 1.0;
  const vec3 d_slide = (f_t + c_t * v_t) * (s_t > 0.0 ? -1.0 / s_t : 0.0);
  for (int a = 0; a < 3; ++a)
    d_t[a] = sliding ? d_slide[a] : d_t[a];

  const vec3 f_nd = f_damping * n;
  h.e_norm -= 0.5 * (h.normal_damping_force + f_nd).dot(dx);
  h.e_tang -= 0.5 * (h.tangential_force + f_t).dot(dx);
  h.tangential_displacement = d_t;
  h.normal_damping_force = f_nd;
  h.tangential_force = f_t;
  h.overlap = overlap;
  h.touching = true;
  return {f_n * n + f_t, f_n};
}

} // namespace contact_law
} // namespace minidem
