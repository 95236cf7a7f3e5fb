// The Rayleigh time of a sphere, the scale of a DEM time step (SPEC §13): the time a Rayleigh
// surface wave takes to cross half the sphere, T_R = π R √(ρ/G) / (0.1631 ν + 0.8766) with
// G = E/(2(1 + ν)) (Li, Xu & Thornton 2005's fit of the Rayleigh wave speed).
#pragma once

#include <dembreak/material.hpp>

#include <cmath>
#include <numbers>

namespace dembreak::host {

/// T_R (s) of a sphere of radius (m) and density (kg/m³) with elastic constants c (SPEC §13).
[[nodiscard]] inline double rayleigh_time(double radius, double density, const elastic_params& c) {
  const double g = c.youngs_modulus / (2.0 * (1.0 + c.poisson_ratio));
  return std::numbers::pi * radius * std::sqrt(density / g) / (0.1631 * c.poisson_ratio + 0.8766);
}

} // namespace dembreak::host
