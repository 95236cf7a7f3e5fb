// The pieces every role concept is built from (DESIGN "Policies and the model").
//
// A role's parameters are the model's own type, M::params: a copyable aggregate whose validate()
// throws invalid_parameter naming the parameter, its value and the valid range (SPEC §1). A model
// is built from them, and its constructor validates them.
//
// clang-format off
// | expression   | type                  | meaning                                             |
// |--------------|-----------------------|-----------------------------------------------------|
// | M::params    | RoleParams            | the role's parameters (a material-file section)     |
// | p.validate() | (any)                 | throws invalid_parameter when p is out of range     |
// | M(p)         | M                     | the model of parameters p, validated                |
// clang-format on
#pragma once

#include <concepts>

namespace dembreak {

/// A role parameter aggregate: copyable and checked by validate().
template <class P>
concept RoleParams = std::copy_constructible<P> && requires(const P& p) {
  p.validate();
};

/// A model with role parameters M::params, built from them.
template <class M>
concept ParameterisedBy =
    RoleParams<typename M::params> && std::constructible_from<M, const typename M::params&>;

} // namespace dembreak
