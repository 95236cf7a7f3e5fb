// A discharge of minidem: a region whose particles leave the run as product (issue 19). The region
// is a box, or the side of a plane opposite its normal ("below" it). Between steps each particle
// whose centre is in the region is removed (engine::remove_particle: its contacts end through the
// model) and recorded in product.csv: time, uid, origin (the uid of the fed or initial particle
// it was broken from), material (its index in the scenario), size (diameter), mass. A particle
// queued for breakage leaves at the next step, as its fragments. The mass ledger of a run with a
// discharge:
//   added = product + hold-up (particles now) + banked fines + lost
// where lost is what the model discarded plus what left otherwise (the bounds). The product's
// size distribution counts the fines bank at its classes' upper edges (the fines are finer than
// the smallest fragment and would leave with the product); P80 is where it passes 80 % of the
// mass, interpolated linearly between sizes.
#pragma once

#include <dembreak/errors.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "engine.hpp"

namespace minidem {

struct discharge_options {
  bool below_plane = false;                  // else a box
  vec3 lo = vec3::Zero(), hi = vec3::Zero(); // m, the box
  vec3 point = vec3::Zero(); // m, the plane: leaving where (x − point)·normal < 0
  vec3 normal{0.0, 0.0, 1.0};
  double measure_from = 0.0; // s, start of the window of the rates (throughput, power)
};

/// The size (m) below which `fraction` of the mass passes: `sieve` holds (size, mass) points,
/// each mass passing at its size and above (the finest size passes its own mass at once).
[[nodiscard]] inline double passing_size(std::vector<std::pair<double, double>> sieve,
                                         double fraction) {
  std::sort(sieve.begin(), sieve.end());
  double total = 0.0;
  for (const auto& [d, m] : sieve)
    total += m;
  if (!(total > 0.0))
    return 0.0;
  double below = 0.0, d_below = 0.0;
  for (const auto& [d, m] : sieve) {
    if (m <= 0.0)
      continue;
    const double f0 = below / total, f1 = (below + m) / total;
    if (f1 >= fraction)
      return f0 >= fraction || below == 0.0 ? d
                                            : d_below + (d - d_below) * (fraction - f0) / (f1 - f0);
    below += m;
    d_below = d;
  }
  return sieve.back().first;
}

/// A discharge (see the top of this header).
class discharge {
public:
  explicit discharge(const discharge_options& o) : o_(o) {
    if (o_.below_plane ? !(o_.normal.norm() > 0.0) : !(o_.lo.array() < o_.hi.array()).all())
      throw dembreak::invalid_parameter(o_.below_plane
                                            ? "discharge: the plane's normal must be non-zero"
                                            : "discharge: the box needs min < max on every axis");
    o_.normal.normalize();
  }

  /// Whether a centre at x is in the region.
  [[nodiscard]] bool inside(const vec3& x) const {
    if (o_.below_plane)
      return (x - o_.point).dot(o_.normal) < 0.0;
    return (x.array() >= o_.lo.array()).all() && (x.array() <= o_.hi.array()).all();
  }

  /// Removes the particles in the region (between steps), each a row of `csv` (write_header
  /// first); returns how many.
  std::size_t remove(engine& e, std::ostream& csv) {
    const auto& p = e.store();
    std::size_t n = 0;
    for (std::size_t k = 0; k < p.slots(); ++k) {
      if (!p.alive[k] || p.state[k].pending || !inside(p.position[k]))
        continue;
      const double d = 2.0 * p.radius[k], m = p.mass[k];
      csv << e.time() << ',' << p.state[k].uid << ',' << p.origin[k] << ',' << p.material[k] << ','
          << d << ',' << m << '\n';
      sieve_.emplace_back(d, m);
      mass_ += m;
      e.remove_particle(k);
      ++n;
    }
    return n;
  }

  static void write_header(std::ostream& csv) { csv << "time,uid,origin,material,size,mass\n"; }

  [[nodiscard]] double mass() const noexcept { return mass_; } // kg of product (spheres)
  [[nodiscard]] std::size_t count() const noexcept { return sieve_.size(); }
  /// (size, mass) of every product sphere.
  [[nodiscard]] const std::vector<std::pair<double, double>>& sieve() const noexcept {
    return sieve_;
  }
  [[nodiscard]] const discharge_options& options() const noexcept { return o_; }

  /// What a checkpoint keeps (checkpoint.hpp).
  template <class Io> void state_fields(Io& io) { io(mass_, sieve_); }

private:
  discharge_options o_;
  double mass_ = 0.0;
  std::vector<std::pair<double, double>> sieve_;
};

/// The totals of a run that a window of it is measured from: the product (spheres and banked
/// fines) and the walls' work at the window's start.
struct flow_window {
  double start = -1.0;              // s; < 0: not reached yet
  double product = 0.0, work = 0.0; // kg, J at the start

  template <class Io> void state_fields(Io& io) { io(start, product, work); }
};

/// The walls' work on the particles so far (J).
[[nodiscard]] inline double walls_work(const engine& e) {
  double w = 0.0;
  for (const auto& b : e.bodies())
    if (b.kind != body::shape::sphere)
      w += b.load.work;
  return w;
}

/// Banked fines so far (kg), 0 without breakage.
[[nodiscard]] inline double banked_mass(const engine& e) {
  return e.model() ? e.model()->ledger().totals().banked : 0.0;
}

/// Starts the window at the first call at or after measure_from.
inline void mark_window(flow_window& w, const engine& e, const discharge& d) {
  if (w.start < 0.0 && e.time() >= d.options().measure_from)
    w = {e.time(), d.mass() + banked_mass(e), walls_work(e)};
}

/// The summary keys of a run with a discharge (issue 19): throughput (t/h), power (W) and
/// specific energy (kWh/t) over the window, product_p80 (m), and under "mass" feed, product,
/// hold_up, banked, lost (kg) and the ledger's relative residual.
inline void add_flow_summary(nlohmann::json& s, const engine& e, const discharge& d,
                             const flow_window& w) {
  const double banked = banked_mass(e);
  const double model_lost = e.model() ? e.model()->ledger().totals().lost : 0.0;
  const double feed = e.added_mass(), product = d.mass(), hold_up = e.particle_mass();
  const double lost = model_lost + e.removed_mass() - product;
  auto& m = s["mass"];
  m["feed"] = feed;
  m["product"] = product;
  m["hold_up"] = hold_up;
  m["banked"] = banked;
  m["lost"] = lost;
  m["ledger_residual"] =
      feed > 0.0 ? std::abs(feed - product - hold_up - banked - lost) / feed : 0.0;
  const double span = w.start >= 0.0 ? e.time() - w.start : 0.0;
  const double out = product + banked - w.product, work = walls_work(e) - w.work;
  s["window"] = {{"start", w.start}, {"end", e.time()}, {"product", out}, {"work", work}};
  s["throughput"] = span > 0.0 ? out / span * 3.6 : 0.0;        // kg/s → t/h
  s["power"] = span > 0.0 ? work / span : 0.0;                  // W
  s["specific_energy"] = out > 0.0 ? work / out / 3600.0 : 0.0; // J/kg → kWh/t
  auto sieve = d.sieve();
  if (const auto* model = e.model()) {
    const auto& bank = model->fines();
    for (std::size_t mat = 0; mat < bank.materials(); ++mat) {
      const auto masses = bank.mass(mat);
      for (std::size_t k = 0; k < masses.size(); ++k)
        sieve.emplace_back(bank.upper_edge(k), masses[k]);
    }
  }
  s["product_p80"] = passing_size(std::move(sieve), 0.8);
  s["product_count"] = d.count();
  // J: what the particles were given (engine::supplied_energy) and what is left of it now.
  s["energy"] = {{"supplied", e.supplied_energy()},
                 {"stored", e.stored_energy()},
                 {"kinetic", e.kinetic_energy()}};
}

} // namespace minidem
