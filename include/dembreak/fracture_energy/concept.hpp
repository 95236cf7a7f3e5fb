// The fracture-energy role (SPEC §2): what a model of it offers (DESIGN "Policies and the model").
//
// A model gives, for a particle size d (m), the distribution of its specific fracture energy Ef
// (J/kg). The t10 role (SPEC §5) meets it at that distribution: E50b = F⁻¹(F(E)/2). With m a
// const M&, d a double > 0, D the type of m.at(d), dist a const D&, e a double ≥ 0 (J/kg), p a
// double in [0, 1) and u a double in (0, 1):
//
// clang-format off
// | expression         | type                  | meaning                                       |
// |--------------------|-----------------------|-----------------------------------------------|
// | M::params, M(p)    |                       | ParameterisedBy (role.hpp): the section       |
// |                    |                       | "fracture_energy" of a material file          |
// | m.at(d)            | D, semiregular        | the distribution of Ef at size d, computed    |
// |                    |                       | once (a breakage reuses it)                   |
// | dist.cdf(e)        | double                | F(e; d), untruncated                          |
// | dist.quantile(p)   | double                | F⁻¹(p; d), untruncated, finite for p < 1      |
// | dist.sample(u)     | double                | an Ef from the (possibly truncated) model,    |
// |                    |                       | by inversion of a uniform u                   |
// clang-format on
#pragma once

#include <concepts>
#include <utility>

#include "../role.hpp"

namespace dembreak::fracture_energy {

/// The distribution of Ef of one particle size.
template <class D>
concept FractureEnergyDistribution = std::semiregular<D> &&
    requires(const D& dist, double e, double p, double u) {
  { dist.cdf(e) } -> std::same_as<double>;
  { dist.quantile(p) } -> std::same_as<double>;
  { dist.sample(u) } -> std::same_as<double>;
};

/// A model of the fracture-energy role.
template <class M>
concept FractureEnergyModel = ParameterisedBy<M> && std::copy_constructible<M> &&
    requires(const M& m, double d) {
  { m.at(d) } -> FractureEnergyDistribution;
};

/// The distribution type of a fracture-energy model.
template <FractureEnergyModel M> using distribution_of = decltype(std::declval<const M&>().at(1.0));

} // namespace dembreak::fracture_energy
