// The adapter between a host DEM engine and dembreak (SPEC §11, DESIGN "The adapter").
//
// A host specialises dembreak::particle_store_traits<Store> for its particle container; the
// ParticleStore concept checks it. Valid expressions, with s a Store&, cs a const Store&, id a
// traits::id_type and f a const planned_fragment<id_type>&:
//
// clang-format off
// | expression                       | type              | meaning                           |
// |----------------------------------|-------------------|-----------------------------------|
// | traits::id_type                  | std::regular      | the host's particle handle        |
// | traits::diameter(cs, id)         | double            | m                                 |
// | traits::mass(cs, id)             | double            | kg                                |
// | traits::position(cs, id)         | Eigen::Vector3d   | m                                 |
// | traits::velocity(cs, id)         | Eigen::Vector3d   | m/s                               |
// | traits::angular_velocity(cs, id) | Eigen::Vector3d   | rad/s                             |
// | traits::material(cs, id)         | std::size_t       | index into the model's materials  |
// | traits::state(s, id)             | particle_state&   | the library's per-particle state  |
// | traits::remove(s, id)            | void              | BatchParticleStore only: delete   |
// | traits::insert(s, f)             | id_type           | BatchParticleStore only: add      |
// clang-format on
//
// The host protocol: the host reports what happened and applies what the model returns; every
// rule of the model (energy split, damage, the sibling test, compression, the cascade of contact
// ends of breaking particles, fragment origins) is decided in the library, once.
//
// clang-format off
// | when                                    | the host calls                          | the model                                  |
// |-----------------------------------------|-----------------------------------------|--------------------------------------------|
// | a particle enters                       | on_particle_created(s, id, uid)         | assigns Ef (SPEC §2)                       |
// | a contact begins                        | on_contact_begin(s, event)              | counts contacts, sibling contacts (§9)     |
// | each step, each particle (any thread)   | on_compression(s, id, work, approach)   | E_comp, breaks by the trigger (§10)        |
// | a contact ends                          | on_contact_end(s, event)                | split, break test or damage (§3–4)         |
// | between steps                           | break_pending(s, closer) → plan         | ends the breaking particles' contacts      |
// |                                         |                                         | (cascade), places fragments, keeps ledger  |
// | then                                    | removes plan.removals, inserts          | —                                          |
// |                                         | plan.fragments (each with its parent)   |                                            |
// | a particle leaves otherwise             | on_particle_removed(s, id, closer)      | its contacts end; it is not damaged        |
// | force of a particle pair                | sibling_force_scale(s, i, other)        | the §9 coefficient, or 1                   |
// | work of a contact (cacheable)           | compression_share(s, i, other)          | δ_i/δ of §10, 0 for a sibling release      |
// | whether a pair is siblings              | is_sibling_contact(s, i, other)         | the §9 test                                |
// | optional, before break_pending          | set_time(t)                             | the time of the events it logs             |
// clang-format on
//
// `work` is Σ over the particle's contacts this step of compression::work(F_n, share·Δδ) and
// `approach` Σ of compression::approach_energy(m_j, v_n, share), the kinetic energy its free
// loaders still bring (0 for bodies in prescribed motion): the host kit's contact law
// (host/hertz_mindlin.hpp) computes both. `closer` is the host's ContactCloser:
// it ends every open contact of the particles it is given and reports each to the model.
// A domain-decomposed host names a particle it does not own (a ghost) as contact_body::remote.
#pragma once

#include <Eigen/Core>

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>
#include <unordered_map>

namespace dembreak {

/// What the library keeps per particle (SPEC §11). A host stores it (or uses side_state_store).
struct particle_state {
  double fracture_energy = 0.0;    // J/kg, Ef (reduced by damage, §4)
  double compression_energy = 0.0; // J, E_comp accumulated under continuous compression (§10)
  double credit = 0.0; // J, its parent's event's energy still arriving: added to its capacity for
                       // its first loading stroke, spent by contact ends (compression.hpp)
  double stroke_energy = 0.0; // J, U: the stroke's net strain energy (stroke_end unloading, §10)
  double stroke_peak = 0.0;   // J, the stroke's peak U
  std::uint64_t uid = 0;      // unique id, keys the particle's random streams
  std::uint64_t events = 0;   // random-stream counter: draws made for this particle so far
  std::uint64_t sibling_group = 0;    // parent uid while overlapping siblings (§9), else 0
  std::uint32_t contacts = 0;         // contacts now open (on_contact_begin − on_contact_end)
  std::uint32_t sibling_contacts = 0; // of those, contacts with siblings of the same group
  bool pending = false;               // queued for breakage at the next break_pending
};

/// A fragment the library asks the host to insert.
struct fragment {
  Eigen::Vector3d position;         // m
  Eigen::Vector3d velocity;         // m/s, parent's v + ω × (c_j − c_p)
  Eigen::Vector3d angular_velocity; // rad/s, the parent's
  double diameter;                  // m
  double mass;                      // kg
  std::size_t material;
  particle_state state;     // fresh Ef by its own size, uid derived from the parent's
  std::uint64_t parent_uid; // the parent's uid
};

/// A fragment with its parent's id in the host (its uid is in fragment::parent_uid).
template <class Id> struct planned_fragment : fragment { Id parent; };

/// Specialise for a host store type; see the table above.
template <class Store> struct particle_store_traits;

template <class S>
concept ParticleStore = requires(S& s, const S& cs, typename particle_store_traits<S>::id_type id) {
  requires std::regular<typename particle_store_traits<S>::id_type>;
  { particle_store_traits<S>::diameter(cs, id) } -> std::convertible_to<double>;
  { particle_store_traits<S>::mass(cs, id) } -> std::convertible_to<double>;
  { particle_store_traits<S>::position(cs, id) } -> std::same_as<Eigen::Vector3d>;
  { particle_store_traits<S>::velocity(cs, id) } -> std::same_as<Eigen::Vector3d>;
  { particle_store_traits<S>::angular_velocity(cs, id) } -> std::same_as<Eigen::Vector3d>;
  { particle_store_traits<S>::material(cs, id) } -> std::convertible_to<std::size_t>;
  { particle_store_traits<S>::state(s, id) } -> std::same_as<particle_state&>;
};

/// A store that can apply a breakage plan itself, one particle at a time (apply_plan).
template <class S>
concept BatchParticleStore = ParticleStore<S> &&
    requires(S& s, typename particle_store_traits<S>::id_type id,
             const planned_fragment<typename particle_store_traits<S>::id_type>& f) {
  { particle_store_traits<S>::remove(s, id) } -> std::same_as<void>;
  {
    particle_store_traits<S>::insert(s, f)
    } -> std::same_as<typename particle_store_traits<S>::id_type>;
};

/// One body of a contact: a particle of the store, a particle the host does not own (a ghost of
/// a domain-decomposed host: its material and sibling group, its own side handled by its owner),
/// or a piece of geometry of given stiffness.
template <class Id> struct contact_body {
  enum class kind : std::uint8_t { particle, remote, geometry };
  kind type = kind::geometry;
  Id id{};                         // the particle, when kind::particle
  double stiffness = 0.0;          // Pa, k = Y/(1 − ν²) of the geometry (eq. III.4)
  std::size_t material = 0;        // of a remote particle
  std::uint64_t sibling_group = 0; // of a remote particle (SPEC §9)

  [[nodiscard]] bool is_particle() const noexcept { return type == kind::particle; }
  [[nodiscard]] bool is_remote() const noexcept { return type == kind::remote; }
  [[nodiscard]] bool is_geometry() const noexcept { return type == kind::geometry; }

  static contact_body particle(Id i) { return {kind::particle, i, 0.0, 0, 0}; }
  static contact_body remote(std::size_t material, std::uint64_t sibling_group) {
    return {kind::remote, Id{}, 0.0, material, sibling_group};
  }
  static contact_body geometry(double k) { return {kind::geometry, Id{}, k, 0, 0}; }
};

/// A contact as the host reports it (SPEC §11): its bodies, at its end the dissipated energies,
/// the normal, and the overlap it had (the deepest contact of a particle broken by compression
/// gives the plane of its largest fragments, §9).
template <class Id> struct contact_event {
  contact_body<Id> first{};
  contact_body<Id> second{};
  double e_norm = 0.0;                   // J, normal dissipated energy of the whole contact
  double e_tang = 0.0;                   // J, tangential dissipated energy
  Eigen::Vector3d normal{0.0, 0.0, 1.0}; // unit contact normal
  double overlap = 0.0;                  // m, δ when the contact ended (≥ 0)
};

/// The model's handler of the contacts a ContactCloser ends: a non-owning callable reference.
template <class Id> class contact_sink {
public:
  template <std::invocable<const contact_event<Id>&> F>
  explicit contact_sink(F& f) noexcept : object_(&f), call_(&call<F>) {}
  void operator()(const contact_event<Id>& e) const { call_(object_, e); }

private:
  template <class F> static void call(void* f, const contact_event<Id>& e) {
    (*static_cast<F*>(f))(e);
  }
  void* object_;
  void (*call_)(void*, const contact_event<Id>&);
};

/// The host's side of the cascade (SPEC §3, §9): `closer.close(ids, sink)` ends every open
/// contact of the particles `ids` (both ids still valid), reports each to `sink` with its
/// dissipated energies, normal and overlap, forgets them, and returns whether another round is
/// needed: for a host with one domain, !ids.empty(); a domain-decomposed host returns whether
/// any domain had ids (its partners' contacts may have queued further particles anywhere).
template <class C, class Id>
concept ContactCloser = requires(C& c, std::span<const Id> ids, contact_sink<Id> sink) {
  { c.close(ids, sink) } -> std::convertible_to<bool>;
};

/// A ContactCloser for hosts whose contacts are all ended when break_pending runs.
template <class Id> struct no_open_contacts {
  bool close(std::span<const Id> ids, contact_sink<Id>) const noexcept { return !ids.empty(); }
};

/// Per-particle library state for hosts with no spare per-particle storage: keyed by host id.
template <class Id, class Hash = std::hash<Id>> class side_state_store {
public:
  particle_state& operator[](const Id& id) { return states_[id]; }
  void erase(const Id& id) { states_.erase(id); }
  [[nodiscard]] std::size_t size() const noexcept { return states_.size(); }

private:
  std::unordered_map<Id, particle_state, Hash> states_;
};

} // namespace dembreak
