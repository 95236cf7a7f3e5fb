// The appearance role (SPEC §6): what a model of it offers (DESIGN "Policies and the model").
//
// With a an `const A&`, p an `const A::params&`, t10 a double (%) and x a double (fragment size /
// parent size):
//
// clang-format off
// | expression            | type                       | meaning                                 |
// |-----------------------|----------------------------|-----------------------------------------|
// | A::params             | a type with validate()     | the role's parameters, a material-file  |
// |                       |                            | section ("appearance")                  |
// | A(p)                  | A                          | validates p                             |
// | a.passing(t10)        | a PassingCurve             | P(x) of a breakage of intensity t10     |
// | curve(x)              | convertible to double      | cumulative mass % passing x, P(1) = 100 |
// clang-format on
#pragma once

#include <concepts>

#include "../role.hpp"

namespace dembreak::appearance {

/// A cumulative passing curve P(x) in percent of x = fragment size / parent size.
template <class P>
concept PassingCurve = std::copy_constructible<P> && requires(const P& curve, double x) {
  { curve(x) } -> std::convertible_to<double>;
};

/// A model of the appearance role.
template <class A>
concept AppearanceModel = ParameterisedBy<A> && std::copy_constructible<A> &&
    requires(const A& a, double t10) {
  { a.passing(t10) } -> PassingCurve;
};

} // namespace dembreak::appearance
