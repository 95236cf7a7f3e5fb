// Material parameters and their validation (SPEC §1).
//
// Plain aggregates, one per role, each with validate() that throws invalid_parameter naming the
// parameter, its value and the valid range. The role models (fracture_energy::lognormal,
// damage::tavares, ...) take these aggregates and validate them in their constructors.
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "errors.hpp"

namespace dembreak {

namespace detail {
[[nodiscard]] inline bool positive(double v) {
  return std::isfinite(v) && v > 0.0;
}
[[nodiscard]] inline bool non_negative(double v) {
  return std::isfinite(v) && v >= 0.0;
}
} // namespace detail

/// Fracture-energy distribution, eqs. II.1, II.2, II.4, III.1 (SPEC §2).
struct fracture_energy_params {
  double e_inf;                   // J/kg, asymptotic median specific fracture energy E∞
  double d0;                      // m, size-effect length
  double phi;                     // -, size-effect exponent φ
  double sigma_inf;               // -, lognormal standard deviation of ln Ef at large size
  std::optional<double> d_star{}; // m, size effect of σ (II.4); absent: σ constant
  std::optional<double> theta{};  // -, exponent of the σ size effect (II.4)
  double truncation = 4.0;        // -, upper truncation Ef ≤ truncation·E50 (III.1)

  void validate() const {
    require(detail::positive(e_inf), "fracture_energy.e_inf", e_inf, "finite and > 0 (J/kg)");
    require(detail::non_negative(d0), "fracture_energy.d0", d0, "finite and >= 0 (m)");
    require(detail::non_negative(phi), "fracture_energy.phi", phi, "finite and >= 0");
    require(detail::positive(sigma_inf), "fracture_energy.sigma_inf", sigma_inf, "finite and > 0");
    require(d_star.has_value() == theta.has_value(), "fracture_energy.d_star", d_star.value_or(NAN),
            "given together with fracture_energy.theta");
    if (d_star) {
      require(detail::non_negative(*d_star), "fracture_energy.d_star", *d_star,
              "finite and >= 0 (m)");
      require(detail::non_negative(*theta), "fracture_energy.theta", *theta, "finite and >= 0");
    }
    require(std::isfinite(truncation) && truncation > 1.0, "fracture_energy.truncation", truncation,
            "finite and > 1");
  }
};

/// Damage accumulation, eqs. II.7, II.8, III.5 (SPEC §4).
struct damage_params {
  double gamma; // -, damage exponent γ

  void validate() const {
    require(detail::positive(gamma), "damage.gamma", gamma, "finite and > 0");
  }
};

/// Breakage intensity, eqs. III.6, III.7 (SPEC §5).
struct t10_params {
  double A;       // %, maximum t10
  double b_prime; // -, energy coefficient b'

  void validate() const {
    require(std::isfinite(A) && A > 0.0 && A <= 100.0, "t10.A", A, "in (0, 100] (%)");
    require(detail::positive(b_prime), "t10.b_prime", b_prime, "finite and > 0");
  }
};

/// Parameters (Z_n, W_n) of one incomplete-beta t_n curve (eq. II.5).
struct beta_pair {
  double z;
  double w;
};

/// Incomplete-beta appearance function, t_n for n ∈ {2, 4, 25, 50, 75} (SPEC §6).
struct appearance_params {
  static constexpr std::array<int, 5> n{2, 4, 25, 50, 75};
  // Table IV.4: material-independent fit over the UFRJ drop-weight database.
  std::array<beta_pair, 5> t_n{
      {{0.9592, 5.7796}, {1.1048, 2.6186}, {0.9809, 0.5235}, {0.9555, 0.3389}, {0.9338, 0.2547}}};

  void validate() const {
    for (std::size_t k = 0; k < t_n.size(); ++k) {
      const std::string name = "appearance.t" + std::to_string(n[k]);
      require(detail::positive(t_n[k].z), name + ".Z", t_n[k].z, "finite and > 0");
      require(detail::positive(t_n[k].w), name + ".W", t_n[k].w, "finite and > 0");
    }
  }
};

/// Elastic constants of a body (SPEC §1, §3, §13).
struct elastic_params {
  double youngs_modulus; // Pa, Y
  double poisson_ratio;  // -, ν

  void validate() const {
    require(detail::positive(youngs_modulus), "elastic.youngs_modulus", youngs_modulus,
            "finite and > 0 (Pa)");
    require(std::isfinite(poisson_ratio) && poisson_ratio > -1.0 && poisson_ratio < 0.5,
            "elastic.poisson_ratio", poisson_ratio, "in (-1, 0.5)");
  }

  /// Contact stiffness k = Y/(1 − ν²), eq. III.4.
  [[nodiscard]] double stiffness() const {
    return youngs_modulus / (1.0 - poisson_ratio * poisson_ratio);
  }
};

/// Everything the model knows of one breakable material.
struct material {
  std::string name;
  fracture_energy_params fracture_energy;
  damage_params damage;
  t10_params t10;
  appearance_params appearance{};
  std::optional<elastic_params> elastic{};
  std::optional<double> density{}; // kg/m³

  void validate() const {
    fracture_energy.validate();
    damage.validate();
    t10.validate();
    appearance.validate();
    if (elastic)
      elastic->validate();
    if (density)
      require(detail::positive(*density), "density", *density, "finite and > 0 (kg/m³)");
  }
};

} // namespace dembreak
