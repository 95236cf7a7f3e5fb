// breakage_model: the one entry point a host DEM engine calls (DESIGN "The adapter", SPEC §3–11).
//
// The host reports contact begins and ends (and, for particles with two or more contacts, each
// step of each contact); the model applies the energy split, the breakage test and damage, or
// queues the particle for breakage. After its force loop the host calls apply_pending, which
// replaces every queued particle by placed fragments and keeps the mass ledger. Every random
// number is drawn from a stream keyed by (seed, particle uid, that particle's event counter), so
// results do not depend on event order between particles, thread count or domain decomposition.
//
// Host obligations: particle ids stay valid until apply_pending returns (removing one particle
// does not move another); on_particle_created for every particle that enters (with a unique
// non-zero uid); on_contact_begin / on_contact_end for every particle contact and every
// particle–geometry contact; on_contact_step every step for the contacts of particles with two
// or more contacts (state.contacts ≥ 2) — or, one side at a time and possibly in parallel,
// add_compression and then serially compression_reached — and with compression_trigger =
// end_of_loading settle_loading once per step after them; the host multiplies the normal repulsion
// between particles i and j by sibling_force_scale(store, i, j). Contacts of a particle queued for
// breakage (state.pending) are best ended before apply_pending, with both ids valid (the model
// skips the pending side; minidem does this); one found only after the removal is reported for
// the survivor, the removed side given as contact_body::geometry(its stiffness).
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <ostream>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "appearance.hpp"
#include "compression.hpp"
#include "concepts.hpp"
#include "config.hpp"
#include "damage.hpp"
#include "energy_split.hpp"
#include "errors.hpp"
#include "families.hpp"
#include "fracture_energy.hpp"
#include "mass_balance.hpp"
#include "material.hpp"
#include "packing.hpp"
#include "random.hpp"
#include "t10.hpp"

namespace dembreak {

/// The defaults with the mass balance chosen at run time: a mass_balance::selectable given to
/// the constructor (how minidem and the LAMMPS plugin offer SPEC §8's three policies).
struct selectable_config : default_config {
  using mass_balance_model = mass_balance::selectable;
};

/// Options of a breakage_model that are not material parameters.
struct model_options {
  std::uint64_t seed = 0;
  energy_split::params energy_split{};   // c_n, c_t, E_min, k_steel (§3)
  families::params families{};           // r, n_c, relative minimum size (§7, §8)
  families::table_params family_table{}; // t10 grid, families per value, selection (§7)
  mass_balance::bank::params bank{};     // size classes of the fines bank (§8)
  packing::params packing{};             // fragment placement (§9)
  double min_size = 0.0;                 // m, absolute minimum fragment size (§8)
  double sibling_coefficient = 0.2;      // -, sibling repulsion factor (§9, Barrios et al. 2015)
  compression::trigger compression_trigger = compression::trigger::threshold; // §10
  bool log_events = true;                                                     // keep the event log

  void validate() const {
    energy_split.validate();
    families.validate();
    family_table.validate();
    bank.validate();
    packing.validate();
    require(detail::non_negative(min_size), "min_size", min_size, "finite and >= 0 (m)");
    require(std::isfinite(sibling_coefficient) && sibling_coefficient > 0.0 &&
                sibling_coefficient <= 1.0,
            "sibling_coefficient", sibling_coefficient, "in (0, 1]");
  }
};

/// Which rule broke a particle.
enum class breakage_rule { impact, compression };

struct breakage_record {
  std::uint64_t uid; // of the parent
  std::size_t material;
  double size;                // m
  double mass;                // kg
  double e_ef;                // J, effective energy (E_comp for compression)
  double t10;                 // %, of III.6
  double table_t10;           // %, of the family set used
  std::size_t family;         // index in that set
  std::size_t fragments;      // number inserted
  double mass_error;          // |m_p − Σ m_j − banked − lost| / m_p
  double max_sibling_overlap; // m
  double sibling_energy;      // J, elastic energy stored in sibling overlaps
  breakage_rule rule;
};

struct damage_record {
  std::uint64_t uid;
  double ratio;           // x = E_ef/(Ef·m_p)
  double damage;          // D
  double fracture_energy; // J/kg, Ef after damage
};

/// What happened, for a host to read or write to CSV.
struct event_log {
  std::vector<breakage_record> breakages;
  std::vector<damage_record> damages;

  void write_breakages_csv(std::ostream& out) const {
    out << "uid,material,size,mass,e_ef,t10,table_t10,family,fragments,mass_error,"
           "max_sibling_overlap,sibling_energy,rule\n";
    out.precision(17);
    for (const auto& b : breakages)
      out << b.uid << ',' << b.material << ',' << b.size << ',' << b.mass << ',' << b.e_ef << ','
          << b.t10 << ',' << b.table_t10 << ',' << b.family << ',' << b.fragments << ','
          << b.mass_error << ',' << b.max_sibling_overlap << ',' << b.sibling_energy << ','
          << (b.rule == breakage_rule::impact ? "impact" : "compression") << '\n';
  }
  void write_damages_csv(std::ostream& out) const {
    out << "uid,ratio,damage,fracture_energy\n";
    out.precision(17);
    for (const auto& d : damages)
      out << d.uid << ',' << d.ratio << ',' << d.damage << ',' << d.fracture_energy << '\n';
  }
};

/// Hertz elastic energy (8/15)·E*·√R*·δ^(5/2) of an overlap δ between spheres of radii r_i, r_j
/// of one material (SPEC §13): the default law for breakage_record::sibling_energy.
struct hertz_energy {
  double operator()(double r_i, double r_j, double overlap, const elastic_params& e) const {
    const double e_star = 0.5 * e.stiffness();
    const double r_star = r_i * r_j / (r_i + r_j);
    return 8.0 / 15.0 * e_star * std::sqrt(r_star) * overlap * overlap * std::sqrt(overlap);
  }
};

template <ParticleStore Store, BreakageConfig Config = default_config> class breakage_model {
public:
  using traits = particle_store_traits<Store>;
  using id_type = typename traits::id_type;
  using event = contact_event<id_type>;

  using mass_balance_type = typename Config::mass_balance_model;
  using material_type = basic_material<Config>;

  /// Builds a family table per material (about 20 ms each with the defaults). `balance` is the
  /// mass-balance policy with its parameters (SPEC §8), e.g. a mass_balance::selectable.
  breakage_model(std::vector<material_type> materials, const model_options& options,
                 mass_balance_type balance = {})
      : breakage_model(materials, build_tables(materials, options), options, balance) {}

  /// With family tables built before (e.g. read with io::read_family_table), one per material.
  breakage_model(const std::vector<material_type>& materials,
                 std::vector<families::family_table> tables, const model_options& options,
                 mass_balance_type balance = {})
      : options_(options), split_(options.energy_split), packer_(options.packing),
        mass_balance_(balance), fines_(materials.size(), options.families.ratio, options.bank) {
    options_.validate();
    require(!materials.empty(), "materials", 0.0, "at least one material");
    require(tables.size() == materials.size(), "family tables", double(tables.size()),
            "one per material (" + std::to_string(materials.size()) + ")");
    for (std::size_t k = 0; k < materials.size(); ++k) {
      const auto& m = materials[k];
      m.validate();
      if (!m.elastic)
        throw invalid_parameter("material '" + m.name +
                                "': elastic is required by breakage_model (energy split, "
                                "compression share, sibling energy)");
      materials_.push_back({m, typename Config::fracture_energy_model(m.fracture_energy),
                            typename Config::damage_model(m.damage),
                            typename Config::t10_model(m.t10), m.elastic->stiffness(),
                            std::move(tables[k])});
    }
    pending_.reserve(64);
  }

  /// Assigns Ef (SPEC §2) to a particle entering the simulation; `uid` must be unique and ≠ 0.
  /// (Fragments made by apply_pending get theirs there, from their parent's breakage stream.)
  void on_particle_created(Store& s, id_type id, std::uint64_t uid) {
    require(uid != 0, "uid", 0.0, "non-zero (0 means none)");
    auto& st = traits::state(s, id);
    st = particle_state{};
    st.uid = uid;
    random::stream rng(options_.seed, uid, 0);
    st.fracture_energy = at_size(s, id).sample(rng.uniform());
    st.events = 1;
  }

  /// A contact starts: counts it (and sibling contacts, for the release of §9).
  void on_contact_begin(Store& s, const event& e) {
    const bool siblings = are_siblings(s, e);
    for (const auto* b : {&e.first, &e.second})
      if (b->is_particle) {
        auto& st = traits::state(s, b->id);
        ++st.contacts;
        st.sibling_contacts += siblings ? 1 : 0;
      }
  }

  /// A contact ends with dissipated energies e.e_norm, e.e_tang (J): energy split, breakage
  /// test, damage (SPEC §3–4). Non-finite or negative energies throw and change nothing.
  void on_contact_end(Store& s, const event& e) {
    require(std::isfinite(e.e_norm) && e.e_norm >= 0.0, "contact_event.e_norm", e.e_norm,
            "finite and >= 0 (J)");
    require(std::isfinite(e.e_tang) && e.e_tang >= 0.0, "contact_event.e_tang", e.e_tang,
            "finite and >= 0 (J)");
    const bool siblings = are_siblings(s, e);
    const bool ignored = split_.ignored(e.e_norm, e.e_tang);
    for (const auto* b : {&e.first, &e.second}) {
      if (!b->is_particle)
        continue;
      auto& st = traits::state(s, b->id);
      if (!ignored && !st.pending)
        impact(s, b->id, other(s, e, *b), e);
      close_contact(st, siblings);
    }
  }

  /// One step of a contact of a particle with ≥ 2 contacts: E_comp accumulation (SPEC §10).
  void on_contact_step(Store& s, const event& e) {
    require(std::isfinite(e.normal_force), "contact_event.normal_force", e.normal_force,
            "finite (N)");
    require(std::isfinite(e.overlap_change), "contact_event.overlap_change", e.overlap_change,
            "finite (m)");
    for (const auto* b : {&e.first, &e.second}) {
      if (!b->is_particle)
        continue;
      const double share = overlap_share(s, b->id, b == &e.first ? e.second : e.first);
      if (add_compression(s, b->id, compression::work(e.normal_force, share * e.overlap_change)))
        compression_reached(s, b->id, e.normal);
    }
  }

  /// Particle `id`'s share δ_i/δ of the overlap of a contact with `other` (SPEC §10): fixed
  /// while both exist, so a host may compute it once per contact.
  [[nodiscard]] double overlap_share(const Store& s, id_type id,
                                     const contact_body<id_type>& other) const {
    const double k_other = other.is_particle ? stiffness(s, other.id) : other.stiffness;
    return compression::overlap_share(stiffness(s, id), k_other, !other.is_particle);
  }

  /// The part of on_contact_step for particle `id` alone: adds `work` ≥ 0 (J, finite, unchecked),
  /// compression::work of one or more of its contacts this step, to its E_comp (SPEC §10) and
  /// returns true when E_comp has reached Ef·m_p; the host then calls compression_reached. It
  /// writes only `id`'s state, so a host may call it concurrently for distinct particles
  /// (minidem does, once per particle and step with the sum over its loading contacts). With
  /// trigger::threshold nothing is added once Ef·m_p is reached.
  bool add_compression(Store& s, id_type id, double work) {
    auto& st = traits::state(s, id);
    if (st.pending || st.contacts < 2)
      return false;
    const double limit = st.fracture_energy * traits::mass(s, id);
    if (options_.compression_trigger == compression::trigger::threshold &&
        st.compression_energy >= limit)
      return false; // reached earlier in this step: breaks with that E_comp
    st.compression_energy += work;
    return st.compression_energy >= limit;
  }

  /// Particle `id`'s E_comp has reached Ef·m_p (add_compression returned true) in a contact of
  /// unit normal `normal`: it is queued for breakage, at once or at the end of its loading stroke
  /// (model_options::compression_trigger). Call serially; repeated calls are harmless.
  void compression_reached(Store& s, id_type id, const Eigen::Vector3d& normal) {
    auto& st = traits::state(s, id);
    if (st.pending)
      return;
    if (options_.compression_trigger == compression::trigger::threshold)
      queue(st, id, st.compression_energy, normal, breakage_rule::compression);
    else if (std::none_of(loaded_.begin(), loaded_.end(),
                          [&](const auto& l) { return l.uid == st.uid; }))
      loaded_.push_back({st.uid, id, st.compression_energy, -1.0, normal});
  }

  /// With compression_trigger = end_of_loading: queues the particles past their fracture energy
  /// whose E_comp did not grow since the last call (SPEC §10, compression.hpp). Call once per
  /// step, after the step's contact events and before pending() / apply_pending.
  void settle_loading(Store& s) {
    std::erase_if(loaded_, [&](auto& l) {
      auto& st = traits::state(s, l.id);
      if (st.uid != l.uid || st.pending)
        return true;                                        // gone, or broken otherwise
      l.energy = std::max(l.energy, st.compression_energy); // E_comp resets at ≤ 1 contact
      if (st.compression_energy > l.settled) {
        l.settled = st.compression_energy; // still loading
        return false;
      }
      queue(st, l.id, l.energy, l.normal, breakage_rule::compression);
      return true;
    });
  }

  /// The factor for the normal repulsion between particles i and j (SPEC §9).
  [[nodiscard]] double sibling_force_scale(Store& s, id_type i, id_type j) const {
    const auto g = traits::state(s, i).sibling_group;
    return g != 0 && g == traits::state(s, j).sibling_group ? options_.sibling_coefficient : 1.0;
  }

  /// Replaces every queued particle by its fragments (SPEC §5–9); returns how many broke.
  /// `energy(r_i, r_j, overlap, elastic)` gives the elastic energy of a sibling overlap (J).
  template <class Energy = hertz_energy>
  std::size_t apply_pending(Store& s, const Energy& energy = {}) {
    std::sort(pending_.begin(), pending_.end(),
              [](const auto& a, const auto& b) { return a.uid < b.uid; });
    for (const auto& p : pending_)
      break_particle(s, p, energy);
    const std::size_t broken = pending_.size();
    pending_.clear();
    return broken;
  }

  [[nodiscard]] std::size_t pending() const noexcept { return pending_.size(); }
  [[nodiscard]] const mass_balance::ledger& ledger() const noexcept { return ledger_; }
  [[nodiscard]] const mass_balance::bank& fines() const noexcept { return fines_; }
  [[nodiscard]] const event_log& log() const noexcept { return log_; }
  /// Moves the records out and leaves the log empty: a long run can write them out now and
  /// then instead of keeping them all (or set model_options::log_events = false).
  [[nodiscard]] event_log take_log() noexcept { return std::exchange(log_, {}); }
  [[nodiscard]] const model_options& options() const noexcept { return options_; }
  [[nodiscard]] const families::family_table& table(std::size_t m) const {
    return materials_.at(m).table;
  }
  [[nodiscard]] const material_type& material_of(std::size_t m) const {
    return materials_.at(m).parameters;
  }

private:
  struct material_model {
    material_type parameters;
    typename Config::fracture_energy_model fracture_energy;
    typename Config::damage_model damage;
    typename Config::t10_model t10;
    double stiffness; // Pa, Y/(1 − ν²)
    families::family_table table;
  };

  struct pending_break {
    std::uint64_t uid;
    id_type id;
    double e_ef; // J
    Eigen::Vector3d normal;
    breakage_rule rule;
  };

  /// The family tables, one per material, by the config's appearance model, family rule and
  /// selection; the run-time twins (selectable_*) take their choice from `o`.
  static std::vector<families::family_table>
  build_tables(const std::vector<material_type>& materials, const model_options& o) {
    using rule_type = typename Config::family_rule_model;
    using selection_type = typename Config::family_selection_model;
    rule_type rule{};
    if constexpr (std::constructible_from<rule_type, families::rule>)
      rule = rule_type(o.families.rule);
    selection_type selection{};
    if constexpr (std::constructible_from<selection_type, families::selection>)
      selection = selection_type(o.family_table.select);
    families::table_params grid = o.family_table;
    grid.select = selection.id();
    std::vector<families::family_table> tables;
    for (std::size_t k = 0; k < materials.size(); ++k) {
      materials[k].validate();
      tables.emplace_back(typename Config::appearance_model(materials[k].appearance),
                          typename Config::t10_model(materials[k].t10).max_t10(), o.families, grid,
                          random::derive_uid(o.seed, k), rule);
    }
    return tables;
  }

  const material_model& model_of(const Store& s, id_type id) const {
    return materials_[static_cast<std::size_t>(traits::material(s, id))];
  }
  using distribution = fracture_energy::distribution_of<typename Config::fracture_energy_model>;
  distribution at_size(const Store& s, id_type id) const {
    return model_of(s, id).fracture_energy.at(traits::diameter(s, id));
  }
  double stiffness(const Store& s, id_type id) const { return model_of(s, id).stiffness; }

  bool are_siblings(Store& s, const event& e) const {
    if (!e.first.is_particle || !e.second.is_particle)
      return false;
    const auto g = traits::state(s, e.first.id).sibling_group;
    return g != 0 && g == traits::state(s, e.second.id).sibling_group;
  }

  /// The other body of the contact, as the energy split and the compression share see it.
  struct other_side {
    bool is_particle;
    double stiffness;
    std::size_t material;
  };
  other_side other(const Store& s, const event& e, const contact_body<id_type>& self) const {
    const auto& o = &self == &e.first ? e.second : e.first;
    if (!o.is_particle)
      return {false, o.stiffness, 0};
    return {true, stiffness(s, o.id), static_cast<std::size_t>(traits::material(s, o.id))};
  }

  void close_contact(particle_state& st, bool siblings) {
    if (st.contacts > 0)
      --st.contacts;
    if (siblings && st.sibling_contacts > 0 && --st.sibling_contacts == 0)
      st.sibling_group = 0;
    if (st.contacts <= 1)
      st.compression_energy = 0.0;
  }

  /// The end of one contact for one particle: break (queue) or damage it (SPEC §3–4).
  void impact(Store& s, id_type id, const other_side& o, const event& e) {
    auto& st = traits::state(s, id);
    const auto material = static_cast<std::size_t>(traits::material(s, id));
    const double k_p = stiffness(s, id);
    const double factor = split_.factor(
        k_p, {.stiffness = o.stiffness, .same_material = o.is_particle && o.material == material});
    const double e_ef = split_.e_ef(factor, e.e_norm, e.e_tang);
    const double capacity = st.fracture_energy * traits::mass(s, id); // J
    if (e_ef >= capacity) {
      queue(st, id, e_ef, e.normal, breakage_rule::impact);
    } else if (e_ef > 0.0) {
      const double x = e_ef / capacity;
      const double d = materials_[material].damage.solve(x);
      st.fracture_energy *= 1.0 - d;
      if (options_.log_events)
        log_.damages.push_back({st.uid, x, d, st.fracture_energy});
    }
  }

  void queue(particle_state& st, id_type id, double e_ef, const Eigen::Vector3d& normal,
             breakage_rule rule) {
    st.pending = true;
    pending_.push_back({st.uid, id, e_ef, normal, rule});
  }

  template <class Energy>
  void break_particle(Store& s, const pending_break& p, const Energy& energy) {
    auto& parent = traits::state(s, p.id);
    const auto mat = static_cast<std::size_t>(traits::material(s, p.id));
    const auto& mm = materials_[mat];
    const double d = traits::diameter(s, p.id);
    const double m = traits::mass(s, p.id);
    const Eigen::Vector3d c_p = traits::position(s, p.id);
    const Eigen::Vector3d v = traits::velocity(s, p.id);
    const Eigen::Vector3d omega = traits::angular_velocity(s, p.id);

    const double t10 = mm.t10.t10(p.e_ef / m, mm.fracture_energy.at(d)); // SPEC §5
    random::stream rng(options_.seed, p.uid, parent.events++);
    const auto choice = mm.table.select(t10, rng); // §7
    sizes_.clear();
    const auto entry = mass_balance_.settle({.parent_mass = m,
                                             .parent_size = d,
                                             .material = mat,
                                             .classes = &choice.set->size_classes(),
                                             .counts = choice.set->counts(choice.family),
                                             .min_size = options_.min_size},
                                            sizes_, fines_); // §8
    const std::size_t n = sizes_.size();
    radii_.resize(n);
    centres_.resize(n);
    for (std::size_t j = 0; j < n; ++j)
      radii_[j] = 0.5 * d * sizes_[j];
    packer_.place(c_p, 0.5 * d, p.normal.normalized(), radii_, rng, centres_); // §9

    // Sibling overlaps (§9): who starts in a sibling group, from squared distances without
    // branches; for the log, the largest overlap and the elastic energy stored in all of them,
    // over the overlapping pairs of each row (kept in `touching_`).
    sibling_.assign(n, 0);
    touching_.resize(n);
    double max_overlap = 0.0;
    double stored = 0.0;
    const elastic_params elastic = *mm.parameters.elastic; // a local: stays in registers
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d c = centres_[i];
      const double r = radii_[i];
      std::uint32_t touches = 0;
      std::size_t row = 0;
      for (std::size_t j = i + 1; j < n; ++j) {
        const double contact = r + radii_[j];
        const std::uint32_t t = (c - centres_[j]).squaredNorm() < contact * contact ? 1 : 0;
        touches |= t;
        sibling_[j] |= t;
        touching_[row] = j;
        row += t;
      }
      sibling_[i] |= touches;
      if (options_.log_events)
        for (const std::size_t j : std::span(touching_).first(row)) {
          const double overlap = r + radii_[j] - (c - centres_[j]).norm();
          max_overlap = std::max(max_overlap, overlap);
          stored += energy(r, radii_[j], overlap, elastic);
        }
    }

    traits::remove(s, p.id);
    mass_balance::exact_sum inserted;
    distribution at{};
    std::array<std::uint64_t, 4> uids{};
    for (std::size_t j = 0; j < n; ++j) {
      fragment f{.position = centres_[j],
                 .velocity = v + omega.cross(centres_[j] - c_p),
                 .angular_velocity = omega,
                 .diameter = d * sizes_[j],
                 .mass = m * sizes_[j] * sizes_[j] * sizes_[j],
                 .material = mat,
                 .state = {}};
      // A fresh Ef by the fragment's own size (SPEC §2), drawn from this breakage's stream;
      // fragments of one class share a size (sizes_ is grouped), so `at` is reused.
      if (j == 0 || sizes_[j] != sizes_[j - 1])
        at = mm.fracture_energy.at(f.diameter);
      f.state.fracture_energy = at.sample(rng.uniform());
      if (j % 4 == 0)
        uids = random::uid_block(p.uid, j / 4); // = derive_uid(p.uid, j)
      f.state.uid = uids[j % 4];
      f.state.events = 1;
      f.state.sibling_group = sibling_[j] ? p.uid : 0;
      inserted.add(f.mass);
      traits::insert(s, f);
    }
    ledger_.record(entry);
    if (options_.log_events)
      log_.breakages.push_back({p.uid, mat, d, m, p.e_ef, t10, choice.set->t10(), choice.family, n,
                                std::abs(m - inserted.value() - entry.banked - entry.lost) / m,
                                max_overlap, stored, p.rule});
  }

  model_options options_;
  typename Config::energy_split_model split_;
  typename Config::packer_model packer_;
  mass_balance_type mass_balance_;
  std::vector<material_model> materials_;
  mass_balance::bank fines_;
  mass_balance::ledger ledger_;
  event_log log_;
  std::vector<pending_break> pending_;
  // Particles past their fracture energy under a loading stroke (end_of_loading): E_comp so far.
  struct loading_stroke {
    std::uint64_t uid;
    id_type id;
    double energy;  // J, the largest E_comp seen
    double settled; // J, E_comp at the last settle_loading (−1: none yet)
    Eigen::Vector3d normal;
  };
  std::vector<loading_stroke> loaded_;
  // Scratch buffers of apply_pending, kept so that steady state allocates nothing.
  std::vector<double> sizes_, radii_;
  std::vector<Eigen::Vector3d> centres_;
  std::vector<std::uint32_t> sibling_; // 1: overlaps a sibling
  std::vector<std::size_t> touching_;  // siblings overlapping the fragment of one row
};

} // namespace dembreak
