// breakage_model: what a host DEM engine talks to (DESIGN "The adapter", SPEC §3–11).
//
// The host reports what happened — particles created, contacts begun and ended with their
// dissipated energies, each particle's compression work per step — and applies what the model
// returns: between steps, break_pending ends the contacts of every particle queued for breakage
// through the host's ContactCloser (a partner that breaks in turn is handled in the next round),
// places the fragments, keeps the mass ledger and returns a breakage_plan of removals and
// fragments (each with its parent) that the host applies in one batch. The protocol table is in
// concepts.hpp. Every random number is drawn from a stream keyed by (seed, particle uid, that
// particle's event counter), so results do not depend on event order between particles, thread
// count or domain decomposition.
//
// Host obligations: particle ids stay valid from a contact event to the plan's application;
// on_particle_created for every particle that enters (a unique non-zero uid); on_contact_begin
// and on_contact_end for every contact of a particle (with particles, with geometry); each step,
// on_compression for every particle (possibly concurrently, for distinct particles); the normal
// repulsion between particles scaled by sibling_force_scale; a contact's compression work
// computed with compression_share.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <istream>
#include <limits>
#include <mutex>
#include <optional>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "appearance.hpp"
#include "breakage_plan.hpp"
#include "compression.hpp"
#include "concepts.hpp"
#include "config.hpp"
#include "damage.hpp"
#include "energy_split.hpp"
#include "errors.hpp"
#include "event_log.hpp"
#include "families.hpp"
#include "fracture_energy.hpp"
#include "io/checkpoint.hpp"
#include "mass_balance.hpp"
#include "material.hpp"
#include "model_options.hpp"
#include "packing.hpp"
#include "random.hpp"
#include "sibling_overlaps.hpp"
#include "t10.hpp"

namespace dembreak {

/// The defaults with the mass balance chosen at run time: a mass_balance::selectable given to
/// the constructor (how minidem and the LAMMPS plugin offer SPEC §8's three policies).
struct selectable_config : default_config {
  using mass_balance_model = mass_balance::selectable;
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

  /// A particle queued for breakage (break_pending's input): what its breakage needs.
  struct pending_break {
    std::uint64_t uid;
    id_type id;
    double e_ef;            // J, the stressing event's energy (t10 is computed from it)
    double absorbed;        // J, what the particle had absorbed when it was queued
    double capacity;        // J, its Ef·m_p then, and its credit
    double arriving;        // J, K: the event's energy still arriving (compression.hpp)
    Eigen::Vector3d normal; // of the breaking contact; zero: of the deepest contact closed
    breakage_rule rule;
    double deepest; // m, the overlap of that contact
  };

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
    // A trigger chosen at run time takes model_options' choice; a fixed one is the config's.
    if constexpr (requires { trigger_.choice = options_.compression_trigger; })
      trigger_.choice = options_.compression_trigger;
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
    const bool siblings = are_siblings(s, e.first, e.second);
    for (const auto* b : {&e.first, &e.second})
      if (b->is_particle()) {
        auto& st = traits::state(s, b->id);
        ++st.contacts;
        st.sibling_contacts += siblings ? 1 : 0;
      }
  }

  /// A contact ends with dissipated energies e.e_norm, e.e_tang (J): energy split, breakage
  /// test, damage (SPEC §3–4), for each particle side that is not queued already nor stays under
  /// compression (model_options::damage_under_compression). The energy of a
  /// contact between siblings is the release of their placement overlap (§9), not an impact,
  /// unless model_options::sibling_energy_breaks. Non-finite or negative energies throw and
  /// change nothing.
  void on_contact_end(Store& s, const event& e) {
    require(std::isfinite(e.e_norm) && e.e_norm >= 0.0, "contact_event.e_norm", e.e_norm,
            "finite and >= 0 (J)");
    require(std::isfinite(e.e_tang) && e.e_tang >= 0.0, "contact_event.e_tang", e.e_tang,
            "finite and >= 0 (J)");
    require(std::isfinite(e.overlap), "contact_event.overlap", e.overlap, "finite (m)");
    const bool siblings = are_siblings(s, e.first, e.second);
    const bool ignored =
        (siblings && !options_.sibling_energy_breaks) || split_.ignored(e.e_norm, e.e_tang);
    for (const auto* b : {&e.first, &e.second}) {
      if (!b->is_particle())
        continue;
      auto& st = traits::state(s, b->id);
      const bool compressed = st.contacts > 2 && !options_.damage_under_compression;
      if (st.pending)
        note_closed_contact(st, e, b == &e.first);
      else if (!ignored && !compressed)
        impact(s, b->id, other(s, b == &e.first ? e.second : e.first), e);
      close_contact(s, b->id, st, siblings);
    }
  }

  /// This step's compression work of particle `id` (J, finite; a negative sum counts as none: Σ
  /// over its contacts of compression::work(F_n, compression_share·Δδ), SPEC §10), the kinetic
  /// energy of approach of its free loaders (J, ≥ 0: compression::approach; 0 from a host that
  /// has only displacement-driven loaders), either a number or a callable returning it, which the
  /// model calls only in the step the particle breaks — so a host may compute it from its stored
  /// contacts then, and not for every particle every step — and the step's signed work (J,
  /// finite: Σ compression::net_work(F_n, compression_share·Δδ), what stroke_end unloading
  /// ends a stroke by; a host that passes none gets `work`, so its strokes end at ≤ 1 contact).
  /// E_comp accumulates while the particle has ≥ 2 contacts; the trigger policy decides whether
  /// it breaks, at Ef·m_p plus the particle's credit (the energy of its parent's stressing event
  /// still arriving, which its first loading spends). Call every step for every particle (the
  /// model ignores those with fewer contacts). It writes only `id`'s state and, rarely, the queue
  /// or the log under a lock: a host may call it concurrently for distinct particles.
  template <class Approach = double>
  requires std::convertible_to<Approach, double> || std::is_invocable_r_v<double, Approach&>
  void on_compression(Store& s, id_type id, double work, Approach&& approach = 0.0,
                      std::optional<double> net = std::nullopt) {
    if (!std::isfinite(work)) [[unlikely]]
      require(false, "compression work", work, "finite (J)");
    if (net && !std::isfinite(*net)) [[unlikely]]
      require(false, "net compression work", *net, "finite (J)");
    auto& st = traits::state(s, id);
    if (st.pending || st.contacts < 2)
      return;
    // A contact force may be slightly tensile at the end of unloading (SPEC §13): no work then.
    const double w = std::max(work, 0.0);
    const double cap = capacity(s, id, st) + st.credit;
    const auto d = trigger_.step(st.compression_energy, w, cap);
    if (d.breaks) [[unlikely]]
      queue_compression(st, id, d, cap, approach); // a bad K throws here, before any change
    st.compression_energy = d.compression_energy;
    if (options_.stroke_end == compression::stroke_end::unloading && !d.breaks) {
      st.stroke_energy = compression::strain_energy(st.stroke_energy, net.value_or(w));
      st.stroke_peak = std::max(st.stroke_peak, st.stroke_energy);
      if (compression::unloaded(st.stroke_energy, st.stroke_peak, options_.stroke_unload_fraction))
          [[unlikely]]
        end_stroke(s, id, st, true);
    }
  }

  /// Whether on_compression uses its `net` argument (model_options::stroke_end unloading): a
  /// host may skip summing the contacts' signed work otherwise.
  [[nodiscard]] bool uses_net_work() const noexcept {
    return options_.stroke_end == compression::stroke_end::unloading;
  }

  /// The simulated time (s) the host is at, for the event log (breakage_record::time).
  void set_time(double time) noexcept { time_ = time; }

  /// Whether particle `id` and `other` are siblings still overlapping (SPEC §9).
  [[nodiscard]] bool is_sibling_contact(Store& s, id_type id, const contact_body<id_type>& other) {
    return are_siblings(s, contact_body<id_type>::particle(id), other);
  }

  /// The factor for the normal repulsion between particle `id` and `other` (SPEC §9).
  [[nodiscard]] double sibling_force_scale(Store& s, id_type id,
                                           const contact_body<id_type>& other) {
    return is_sibling_contact(s, id, other) ? options_.sibling_coefficient : 1.0;
  }
  [[nodiscard]] double sibling_force_scale(Store& s, id_type i, id_type j) {
    return sibling_force_scale(s, i, contact_body<id_type>::particle(j));
  }

  /// Particle `id`'s share δ_i/δ of the overlap of a contact with `other` (SPEC §10), by
  /// stiffness alone: fixed while both exist, so a host may keep it per pair of materials.
  [[nodiscard]] double overlap_share(const Store& s, id_type id,
                                     const contact_body<id_type>& other) const {
    return compression::overlap_share(stiffness(s, id), stiffness_of(s, other),
                                      other.is_geometry());
  }

  /// The share to multiply a contact's Δδ by for particle `id`'s compression work: its overlap
  /// share, or 0 for the release of a sibling overlap (§9) unless sibling_energy_breaks.
  [[nodiscard]] double compression_share(Store& s, id_type id, const contact_body<id_type>& other) {
    if (!options_.sibling_energy_breaks && is_sibling_contact(s, id, other))
      return 0.0;
    return overlap_share(s, id, other);
  }

  /// Breaks every queued particle (SPEC §5–9): first, in rounds, ends the open contacts of the
  /// particles queued since the last round through the host's `closer` (their partners get their
  /// energies and may break in turn); then replaces each queued particle, in uid order, by placed
  /// fragments and records the ledger. Returns the plan the host applies: remove plan.removals,
  /// insert plan.fragments. The plan stays valid until the next call. `energy(r_i, r_j, overlap,
  /// elastic)` gives the elastic energy of a sibling overlap (J), for the log.
  template <ContactCloser<id_type> Closer, class Energy = hertz_energy>
  const breakage_plan<id_type>& break_pending(Store& s, Closer& closer, const Energy& energy = {}) {
    plan_.clear();
    auto sink_fn = [&](const event& e) { on_contact_end(s, e); };
    const contact_sink<id_type> sink(sink_fn);
    for (std::size_t closed = 0;;) {
      std::sort(pending_.begin() + std::ptrdiff_t(closed), pending_.end(),
                [](const auto& a, const auto& b) { return a.uid < b.uid; });
      round_.clear();
      for (std::size_t k = closed; k < pending_.size(); ++k)
        round_.push_back(pending_[k].id);
      closed = pending_.size();
      if (!closer.close(std::span<const id_type>(round_), sink))
        break;
    }
    std::sort(pending_.begin(), pending_.end(),
              [](const auto& a, const auto& b) { return a.uid < b.uid; });
    for (const auto& p : pending_) {
      auto& st = traits::state(s, p.id);
      if (st.contacts != 0)
        throw std::logic_error("breakage_model::break_pending: particle uid " +
                               std::to_string(p.uid) + " still has " + std::to_string(st.contacts) +
                               " open contacts after the host's closer ended them");
      break_particle(s, p, energy);
    }
    pending_.clear();
    return plan_;
  }

  /// break_pending for a host whose contacts are all ended when it is called.
  template <class Energy = hertz_energy>
  const breakage_plan<id_type>& break_pending(Store& s, const Energy& energy = {}) {
    no_open_contacts<id_type> none;
    return break_pending(s, none, energy);
  }

  /// break_pending and then the plan applied (apply_plan), for a store whose traits remove and
  /// insert one particle at a time; returns how many broke.
  template <class Energy = hertz_energy>
  std::size_t apply_pending(Store& s, const Energy& energy = {}) {
    static_assert(BatchParticleStore<Store>, "apply_pending needs traits::remove and ::insert");
    const auto& plan = break_pending(s, energy);
    apply_plan(s, plan);
    return plan.removals.size();
  }
  template <ContactCloser<id_type> Closer, class Energy = hertz_energy>
  std::size_t apply_pending(Store& s, Closer& closer, const Energy& energy = {}) {
    static_assert(BatchParticleStore<Store>, "apply_pending needs traits::remove and ::insert");
    const auto& plan = break_pending(s, closer, energy);
    apply_plan(s, plan);
    return plan.removals.size();
  }

  /// A particle leaves other than by breakage (removed by the host, out of bounds): its open
  /// contacts end through `closer` and give their partners their energies; it is not damaged.
  /// The host removes it afterwards. Not for a queued particle.
  template <ContactCloser<id_type> Closer>
  void on_particle_removed(Store& s, id_type id, Closer& closer) {
    auto& st = traits::state(s, id);
    if (st.pending)
      throw std::logic_error("breakage_model::on_particle_removed: particle uid " +
                             std::to_string(st.uid) + " is queued for breakage");
    auto sink_fn = [&](const event& e) { on_contact_end(s, e); };
    st.pending = true; // its side of each contact is skipped
    const std::array<id_type, 1> ids{id};
    closer.close(std::span<const id_type>(ids), contact_sink<id_type>(sink_fn));
    st.pending = false;
  }

  /// Writes the state the model holds between steps (docs/checkpoint.md): the fingerprint of
  /// its materials and options, the pending queue, the ledger, the fines bank, the event log not
  /// yet taken and the time, bit-exact, in an io::checkpoint file of kind
  /// "dembreak.breakage_model". Not saved, as the constructor rebuilds them from the same materials
  /// and options: the family tables (from options.seed), the trigger's choice, the mass-balance
  /// policy. The per-particle state (particle_state, with each particle's random-stream counter
  /// `events`) is in the host's store: the host saves it (io::checkpoint::put). Call between steps.
  void save_state(std::ostream& out) const {
    namespace ck = io::checkpoint;
    ck::file f;
    ck::writer w;
    w.value(fingerprint());
    w.u64(materials_.size());
    f.add("fingerprint", w);
    w = {};
    w.each(pending_, [](ck::writer& o, const pending_break& p) {
      o.u64(p.uid);
      o.u64(std::uint64_t(p.id));
      for (const double x : {p.e_ef, p.absorbed, p.capacity, p.arriving, p.normal[0], p.normal[1],
                             p.normal[2], p.deepest})
        o.f64(x);
      o.value(std::uint8_t(p.rule));
    });
    f.add("pending", w);
    w = {};
    for (const auto& sum : ledger_.sums())
      for (const double x : sum.parts())
        w.f64(x);
    w.u64(ledger_.events());
    f.add("ledger", w);
    w = {};
    w.u64(fines_.materials());
    for (std::size_t m = 0; m < fines_.materials(); ++m) {
      const auto mass = fines_.mass(m);
      w.values(std::vector<double>(mass.begin(), mass.end()));
    }
    f.add("bank", w);
    w = {};
    w.each(log_.breakages, [](ck::writer& o, const breakage_record& b) {
      o.u64(b.uid);
      o.u64(b.material);
      for (const double x : {b.size, b.mass, b.e_ef, b.t10, b.table_t10})
        o.f64(x);
      o.u64(b.family);
      o.u64(b.fragments);
      for (const double x : {b.mass_error, b.max_sibling_overlap, b.sibling_energy})
        o.f64(x);
      o.value(std::uint8_t(b.rule));
      for (const double x : {b.time, b.absorbed, b.capacity})
        o.f64(x);
    });
    w.each(log_.damages, [](ck::writer& o, const damage_record& d) {
      o.u64(d.uid);
      for (const double x : {d.ratio, d.damage, d.fracture_energy})
        o.f64(x);
    });
    f.add("log", w);
    w = {};
    w.f64(time_);
    f.add("time", w);
    ck::write_file(out, "dembreak.breakage_model", f);
  }

  /// Restores what save_state wrote, from `in` (`source` names it in messages). The whole is read
  /// and verified first — checksum, version, and the fingerprint of the materials and options,
  /// which must be this model's — and only then swapped in: on any error (io::checkpoint's
  /// parse_error naming the source and what is wrong) the model is unchanged.
  void load_state(std::istream& in, const std::string& source = "checkpoint") {
    namespace ck = io::checkpoint;
    auto saved = read_state(in, source);
    // Everything read: swap it in.
    pending_ = std::move(saved.pending);
    ledger_ = saved.ledger;
    fines_ = std::move(saved.fines);
    log_ = std::move(saved.log);
    time_ = saved.time;
    plan_.clear();
  }

  /// Adds another model's state, as save_state wrote it (a model of the same materials and
  /// options, e.g. on another MPI rank), to this one: its ledger to this ledger, its fines bank to
  /// this bank, its event log after this log; the later of the two times. Its queue, whose ids
  /// are another store's, is not taken (a host moves queued breakages with their particles:
  /// queue, set_queue). Verified first as load_state does: on any error the model is unchanged.
  void merge_state(std::istream& in, const std::string& source = "checkpoint") {
    auto saved = read_state(in, source);
    auto sums = ledger_.sums();
    const auto theirs = saved.ledger.sums();
    for (std::size_t k = 0; k < sums.size(); ++k)
      for (const double x : theirs[k].parts())
        sums[k].add(x);
    ledger_ = mass_balance::ledger::from_sums(sums, ledger_.events() + saved.ledger.events());
    for (std::size_t m = 0; m < fines_.materials(); ++m) {
      std::vector<double> mass(fines_.mass(m).begin(), fines_.mass(m).end());
      const auto add = saved.fines.mass(m);
      for (std::size_t k = 0; k < mass.size(); ++k)
        mass[k] += add[k];
      fines_.restore(m, mass);
    }
    log_.breakages.insert(log_.breakages.end(), saved.log.breakages.begin(),
                          saved.log.breakages.end());
    log_.damages.insert(log_.damages.end(), saved.log.damages.begin(), saved.log.damages.end());
    time_ = std::max(time_, saved.time);
  }

  /// The particles queued for breakage, in the order queued (break_pending sorts them by uid).
  [[nodiscard]] std::span<const pending_break> queue() const noexcept { return pending_; }

  /// Replaces the queue by `queue`: for a host whose particles moved (another id, another MPI
  /// rank, a restart file) with their queued breakages. Each entry's particle must be queued
  /// (particle_state::pending) under the entry's uid; else invalid_parameter, and the queue is
  /// unchanged.
  void set_queue(Store& s, std::vector<pending_break> queue) {
    for (const auto& p : queue) {
      const auto& st = traits::state(s, p.id);
      if (!st.pending || st.uid != p.uid)
        throw invalid_parameter("breakage_model::set_queue: the entry of uid " +
                                std::to_string(p.uid) + " names a particle of uid " +
                                std::to_string(st.uid) + (st.pending ? "" : ", not queued") +
                                " (valid: a queued particle of the entry's uid)");
    }
    pending_ = std::move(queue);
  }

  /// A CRC-32 of what the materials and options make the model do: per material its name,
  /// stiffness, Ef's distribution at four sizes, a damage, a t10 and a family drawn from its
  /// table; the energy split and the packing for fixed inputs; the options the model reads at
  /// run time; the mass-balance choice if it has one.
  [[nodiscard]] std::uint32_t fingerprint() const {
    io::checkpoint::writer w;
    for (const auto& mm : materials_) {
      w.text(mm.parameters.name);
      w.f64(mm.stiffness);
      for (const double d : {1e-4, 1e-3, 1e-2, 1e-1}) {
        const auto at = mm.fracture_energy.at(d);
        w.f64(at.sample(0.1));
        w.f64(at.sample(0.5));
        w.f64(mm.t10.t10(100.0, at));
      }
      w.f64(mm.damage.solve(0.5));
      random::stream rng(1, 1, 1);
      const auto choice = mm.table.select(0.5 * mm.t10.max_t10(), rng);
      w.f64(choice.set->t10());
      w.u64(choice.family);
      for (const auto c : choice.set->counts(choice.family))
        w.u64(c);
    }
    // The energy split and the packing, by what they give for fixed inputs.
    const double factor =
        split_.factor(materials_[0].stiffness, {.stiffness = 2e11, .same_material = false});
    w.f64(factor);
    w.f64(split_.e_ef(factor, 1.0, 0.5));
    w.boolean(split_.ignored(1e-6, 1e-6));
    const std::array<double, 3> radii{0.5, 0.3, 0.3};
    std::array<Eigen::Vector3d, 3> centres;
    random::stream rng(1, 2, 3);
    packer_.place(Eigen::Vector3d::Zero(), 1.0, Eigen::Vector3d(0.0, 0.0, 1.0), radii, rng,
                  centres);
    for (const auto& c : centres)
      for (int k = 0; k < 3; ++k)
        w.f64(c[k]);
    const auto& o = options_;
    w.u64(o.seed);
    for (const double x : {o.min_size, o.sibling_coefficient, o.bank.top_size, o.families.ratio})
      w.f64(x);
    w.u64(std::uint64_t(o.bank.classes));
    for (const bool b : {o.sibling_energy_breaks, o.damage_under_compression, o.log_events})
      w.boolean(b);
    w.u64(std::uint64_t(o.compression_trigger));
    w.u64(std::uint64_t(o.stroke_end));
    w.f64(o.stroke_unload_fraction);
    if constexpr (requires(const mass_balance_type& m) {
                    m.choice;
                    m.keep_surplus;
                  }) {
      w.u64(std::uint64_t(mass_balance_.choice));
      w.boolean(mass_balance_.keep_surplus);
    }
    return io::checkpoint::crc32(w.bytes());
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
  /// What save_state wrote, read and verified (load_state, merge_state).
  struct saved_state {
    std::vector<pending_break> pending;
    mass_balance::ledger ledger;
    mass_balance::bank fines;
    event_log log;
    double time;
  };
  saved_state read_state(std::istream& in, const std::string& source) const {
    namespace ck = io::checkpoint;
    const auto f = ck::read_file(in, source, "dembreak.breakage_model");
    auto r = f.section("fingerprint");
    const auto print = r.value<std::uint32_t>();
    const auto count = r.u64();
    r.finish();
    if (count != materials_.size() || print != fingerprint())
      r.fail("written by a model of other materials or options (" + std::to_string(count) +
             " materials, fingerprint " + std::to_string(print) + "; this model: " +
             std::to_string(materials_.size()) + ", " + std::to_string(fingerprint()) + ")");
    r = f.section("pending");
    auto pending = r.each<pending_break>([](ck::reader& i) {
      pending_break p{};
      p.uid = i.u64();
      p.id = static_cast<id_type>(i.u64());
      p.e_ef = i.f64(), p.absorbed = i.f64(), p.capacity = i.f64(), p.arriving = i.f64();
      p.normal = {i.f64(), i.f64(), i.f64()};
      p.deepest = i.f64();
      p.rule = rule_from(i);
      return p;
    });
    r.finish();
    r = f.section("ledger");
    std::array<mass_balance::exact_sum, 4> sums;
    for (auto& sum : sums) {
      std::array<double, 2> parts{};
      parts[0] = r.f64(), parts[1] = r.f64();
      sum = mass_balance::exact_sum::from_parts(parts);
    }
    const auto ledger = mass_balance::ledger::from_sums(sums, r.u64());
    r.finish();
    r = f.section("bank");
    if (r.u64() != fines_.materials())
      r.fail("the fines bank has another number of materials");
    auto fines = fines_;
    for (std::size_t m = 0; m < fines.materials(); ++m) {
      const auto mass = r.values<double>();
      if (mass.size() != fines.mass(m).size())
        r.fail("material " + std::to_string(m) + " has " + std::to_string(mass.size()) +
               " classes, this model's bank " + std::to_string(fines.mass(m).size()));
      fines.restore(m, mass);
    }
    r.finish();
    r = f.section("log");
    event_log log;
    log.breakages = r.each<breakage_record>([](ck::reader& i) {
      breakage_record b{};
      b.uid = i.u64();
      b.material = std::size_t(i.u64());
      b.size = i.f64(), b.mass = i.f64(), b.e_ef = i.f64(), b.t10 = i.f64();
      b.table_t10 = i.f64();
      b.family = std::size_t(i.u64());
      b.fragments = std::size_t(i.u64());
      b.mass_error = i.f64(), b.max_sibling_overlap = i.f64(), b.sibling_energy = i.f64();
      b.rule = rule_from(i);
      b.time = i.f64(), b.absorbed = i.f64(), b.capacity = i.f64();
      return b;
    });
    log.damages = r.each<damage_record>([](ck::reader& i) {
      damage_record d{};
      d.uid = i.u64();
      d.ratio = i.f64(), d.damage = i.f64(), d.fracture_energy = i.f64();
      return d;
    });
    r.finish();
    r = f.section("time");
    const double time = r.f64();
    r.finish();
    return {std::move(pending), ledger, std::move(fines), std::move(log), time};
  }

  struct material_model {
    material_type parameters;
    typename Config::fracture_energy_model fracture_energy;
    typename Config::damage_model damage;
    typename Config::t10_model t10;
    double stiffness; // Pa, Y/(1 − ν²)
    families::family_table table;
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
  double stiffness_of(const Store& s, const contact_body<id_type>& b) const {
    if (b.is_particle())
      return stiffness(s, b.id);
    if (b.is_remote())
      return materials_.at(b.material).stiffness;
    return b.stiffness;
  }
  double capacity(const Store& s, id_type id, const particle_state& st) const {
    return st.fracture_energy * traits::mass(s, id); // J, Ef·m_p
  }
  static Eigen::Vector3d no_normal() { return Eigen::Vector3d::Zero(); }

  std::uint64_t sibling_group(Store& s, const contact_body<id_type>& b) const {
    if (b.is_particle())
      return traits::state(s, b.id).sibling_group;
    return b.is_remote() ? b.sibling_group : 0;
  }
  bool are_siblings(Store& s, const contact_body<id_type>& a,
                    const contact_body<id_type>& b) const {
    if (a.is_geometry() || b.is_geometry())
      return false;
    const auto g = sibling_group(s, a);
    return g != 0 && g == sibling_group(s, b);
  }

  /// The other body of the contact, as the energy split sees it.
  struct other_side {
    bool is_particle; // a particle (local or remote), not geometry
    double stiffness;
    std::size_t material;
  };
  other_side other(const Store& s, const contact_body<id_type>& o) const {
    if (o.is_geometry())
      return {false, o.stiffness, 0};
    const auto m = o.is_remote() ? o.material : static_cast<std::size_t>(traits::material(s, o.id));
    return {true, stiffness_of(s, o), m};
  }

  /// A contact of particle `id` ended: counts, the sibling release (§9), and E_comp, which
  /// ends with ≤ 1 contact — where the trigger may break the particle (§10).
  void close_contact(Store& s, id_type id, particle_state& st, bool siblings) {
    if (st.contacts > 0)
      --st.contacts;
    if (siblings && st.sibling_contacts > 0 && --st.sibling_contacts == 0)
      st.sibling_group = 0;
    if (st.contacts > 1)
      return;
    end_stroke(s, id, st, false);
  }

  /// Particle `id`'s loading stroke is over (model_options::stroke_end, §10): the trigger may
  /// break it; unbroken, stroke_end unloading damages it by its E_comp as an impact would (§4,
  /// x = E_comp/(Ef·m_p) less what the credit covers). E_comp, U and its peak reset. `shared`:
  /// called from on_compression, which may run concurrently (the log is locked).
  void end_stroke(Store& s, id_type id, particle_state& st, bool shared) {
    if (!st.pending && st.compression_energy > 0.0) {
      const double cap = capacity(s, id, st) + st.credit;
      const auto d = trigger_.unloaded(st.compression_energy, cap);
      if (d.breaks) {
        std::unique_lock lock(queue_mutex_, std::defer_lock);
        if (shared)
          lock.lock();
        queue(st, id, d.e_ef - st.credit, st.compression_energy, cap, 0.0, no_normal(),
              breakage_rule::compression);
      } else if (options_.stroke_end == compression::stroke_end::unloading) {
        const double e = spend_credit(st, st.compression_energy);
        if (e > 0.0)
          damage(st, static_cast<std::size_t>(traits::material(s, id)), e / capacity(s, id, st),
                 shared);
      }
      st.credit = 0.0; // a loading stroke is over: so is the parent's event
    }
    st.compression_energy = 0.0;
    st.stroke_energy = st.stroke_peak = 0.0;
  }

  /// Tavares's damage of a particle by an event of x = E/(Ef·m_p) < 1 (SPEC §4), logged.
  void damage(particle_state& st, std::size_t material, double x, bool shared = false) {
    const double d = materials_[material].damage.solve(x);
    st.fracture_energy *= 1.0 - d;
    if (!options_.log_events)
      return;
    std::unique_lock lock(queue_mutex_, std::defer_lock);
    if (shared)
      lock.lock();
    log_.damages.push_back({st.uid, x, d, st.fracture_energy});
  }

  /// A contact of a queued particle ended while its contacts are closed: the deepest gives the
  /// plane of the largest fragments of a compression breakage (§9).
  void note_closed_contact(const particle_state& st, const event& e, bool first) {
    for (auto& p : pending_)
      if (p.uid == st.uid) {
        if (p.rule == breakage_rule::compression && e.overlap > p.deepest) {
          p.deepest = e.overlap;
          p.normal = first ? e.normal : Eigen::Vector3d(-e.normal);
        }
        return;
      }
  }

  /// The end of one contact for one particle: break (queue) or damage it (SPEC §3–4).
  void impact(Store& s, id_type id, const other_side& o, const event& e) {
    auto& st = traits::state(s, id);
    const auto material = static_cast<std::size_t>(traits::material(s, id));
    const double k_p = stiffness(s, id);
    const double factor = split_.factor(
        k_p, {.stiffness = o.stiffness, .same_material = o.is_particle && o.material == material});
    const double e_ef = spend_credit(st, split_.e_ef(factor, e.e_norm, e.e_tang));
    const double cap = capacity(s, id, st); // J
    if (e_ef >= cap) {
      queue(st, id, e_ef, e_ef, cap, 0.0, e.normal, breakage_rule::impact);
    } else if (e_ef > 0.0) {
      damage(st, material, e_ef / cap);
    }
  }

  /// on_compression's trigger broke particle `id`: E_ef with the loaders' K if the trigger adds
  /// it (K asked for now, once), queued.
  template <class Approach>
  void queue_compression(particle_state& st, id_type id, const compression::decision& d, double cap,
                         Approach& approach) {
    double k = 0.0;
    if (d.adds_approach) {
      if constexpr (std::is_invocable_r_v<double, Approach&>)
        k = approach();
      else
        k = static_cast<double>(approach);
      require(std::isfinite(k) && k >= 0.0, "approach energy", k, "finite and >= 0 (J)");
    }
    const std::lock_guard lock(queue_mutex_);
    queue(st, id, d.e_ef + k - st.credit, d.compression_energy, cap,
          d.e_ef + k - d.compression_energy, no_normal(), breakage_rule::compression);
  }

  void queue(particle_state& st, id_type id, double e_ef, double absorbed, double capacity,
             double arriving, const Eigen::Vector3d& normal, breakage_rule rule) {
    st.pending = true;
    if (rule == breakage_rule::compression)
      st.credit = 0.0; // spent: it was part of the capacity
    pending_.push_back({st.uid, id, e_ef, absorbed, capacity, arriving, normal, rule,
                        -std::numeric_limits<double>::infinity()});
  }

  static breakage_rule rule_from(io::checkpoint::reader& r) {
    const auto v = r.value<std::uint8_t>();
    if (v > std::uint8_t(breakage_rule::compression))
      r.fail("a breakage rule of " + std::to_string(v));
    return breakage_rule(v);
  }

  /// Energy (J) reaching a particle, less what its credit still covers (the credit shrinks by it).
  static double spend_credit(particle_state& st, double energy) noexcept {
    const double used = std::min(energy, st.credit);
    st.credit -= used;
    return energy - used;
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
    const Eigen::Vector3d normal = p.normal.squaredNorm() > 0.0
                                       ? Eigen::Vector3d(p.normal.normalized())
                                       : Eigen::Vector3d(0.0, 0.0, 1.0);
    packer_.place(c_p, 0.5 * d, normal, radii_, rng, centres_); // §9

    siblings_.find(centres_, radii_, energy, *mm.parameters.elastic, options_.log_events); // §9

    plan_.removals.push_back(p.id);
    // The event's energy still arriving, and what is left of the parent's own credit: each
    // fragment's first loading spends it before it counts towards its breakage (compression.hpp).
    const double credit = p.arriving + parent.credit;
    mass_balance::exact_sum inserted;
    distribution at{};
    std::array<std::uint64_t, 4> uids{};
    for (std::size_t j = 0; j < n; ++j) {
      planned_fragment<id_type> f{{.position = centres_[j],
                                   .velocity = v + omega.cross(centres_[j] - c_p),
                                   .angular_velocity = omega,
                                   .diameter = d * sizes_[j],
                                   .mass = m * sizes_[j] * sizes_[j] * sizes_[j],
                                   .material = mat,
                                   .state = {},
                                   .parent_uid = p.uid},
                                  p.id};
      // A fresh Ef by the fragment's own size (SPEC §2), drawn from this breakage's stream;
      // fragments of one class share a size (sizes_ is grouped), so `at` is reused.
      if (j == 0 || sizes_[j] != sizes_[j - 1])
        at = mm.fracture_energy.at(f.diameter);
      f.state.fracture_energy = at.sample(rng.uniform());
      if (j % 4 == 0)
        uids = random::uid_block(p.uid, j / 4); // = derive_uid(p.uid, j)
      f.state.uid = uids[j % 4];
      f.state.events = 1;
      f.state.sibling_group = siblings_.in_group(j) ? p.uid : 0;
      f.state.credit = credit;
      inserted.add(f.mass);
      plan_.fragments.push_back(f);
    }
    ledger_.record(entry);
    if (options_.log_events)
      log_.breakages.push_back({p.uid, mat, d, m, p.e_ef, t10, choice.set->t10(), choice.family, n,
                                std::abs(m - inserted.value() - entry.banked - entry.lost) / m,
                                siblings_.max_overlap(), siblings_.stored_energy(), p.rule, time_,
                                p.absorbed, p.capacity});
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
  typename Config::compression_trigger_model trigger_;
  std::mutex queue_mutex_; // on_compression may queue from several threads
  double time_ = 0.0;      // s, set_time
  breakage_plan<id_type> plan_;
  std::vector<id_type> round_; // the particles whose contacts a round of break_pending ends
  // Scratch buffers of break_pending, kept so that steady state allocates nothing.
  std::vector<double> sizes_, radii_;
  std::vector<Eigen::Vector3d> centres_;
  sibling_overlaps siblings_;
};

} // namespace dembreak
