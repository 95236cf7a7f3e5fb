// An alternative damage role (SPEC §4): Miner's linear damage rule (Miner 1945, J. Appl. Mech.
// 12:A159) in energy terms.
//
// Each sub-critical event spends its share x = E_ef/(Ef·m_p) of the particle's remaining
// capacity: D = x, so Ef·m_p becomes Ef·m_p − E_ef and the particle breaks once the energies of
// its events add up to its initial Ef·m_p, whatever their order and size. Under III.5 (tavares)
// many weak events do less than the same energy in a few strong ones. The material file's
// "damage" section is empty: {}.
#pragma once

#include <initializer_list>
#include <string_view>
#include <type_traits>

#include "../damage.hpp"
#include "../errors.hpp"

namespace dembreak::damage {

struct miner_params {
  void validate() const noexcept {}
};

/// Reads the (empty) "damage" section of a material file into miner_params.
template <class Section>
[[nodiscard]] miner_params read_params(const Section& s, std::type_identity<miner_params>) {
  s.allow_only(std::initializer_list<std::string_view>{});
  return {};
}

class miner {
public:
  using params = miner_params;

  explicit miner(const params& p) : p_(p) {}

  [[nodiscard]] const params& parameters() const noexcept { return p_; }

  /// D = x for 0 ≤ x < 1 (x = E_ef/(Ef·m_p)).
  [[nodiscard]] double solve(double x) const {
    require(x >= 0.0 && x < 1.0, "damage ratio x", x, "in [0, 1)");
    return x;
  }

private:
  params p_;
};

static_assert(DamageModel<miner>);

} // namespace dembreak::damage
