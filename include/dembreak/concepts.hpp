// The adapter between a host DEM engine and dembreak (SPEC §11, DESIGN "The adapter").
//
// A host specialises dembreak::particle_store_traits<Store> for its particle container; the
// ParticleStore concept checks it. Valid expressions, with s a Store&, cs a const Store&, id a
// traits::id_type and f a const fragment&:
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
// | traits::remove(s, id)            | void              | delete a particle                 |
// | traits::insert(s, f)             | id_type           | add a fragment, return its id     |
// clang-format on
//
// contact_event<Id> is the aggregate a host fills at the end of a contact (dissipated energies)
// and, for particles with two or more contacts, at every step (normal force, overlap change).
#pragma once

#include <Eigen/Core>

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <unordered_map>

namespace dembreak {

/// What the library keeps per particle (SPEC §11). A host stores it (or uses side_state_store).
struct particle_state {
  double fracture_energy = 0.0;       // J/kg, Ef (reduced by damage, §4)
  double compression_energy = 0.0;    // J, E_comp accumulated under continuous compression (§10)
  std::uint64_t uid = 0;              // unique id, keys the particle's random streams
  std::uint64_t events = 0;           // random-stream counter: draws made for this particle so far
  std::uint64_t sibling_group = 0;    // parent uid while overlapping siblings (§9), else 0
  std::uint32_t contacts = 0;         // contacts now open (on_contact_begin − on_contact_end)
  std::uint32_t sibling_contacts = 0; // of those, contacts with siblings of the same group
  bool pending = false;               // queued for breakage at the next apply_pending
};

/// A fragment the library asks the host to insert.
struct fragment {
  Eigen::Vector3d position;         // m
  Eigen::Vector3d velocity;         // m/s, parent's v + ω × (c_j − c_p)
  Eigen::Vector3d angular_velocity; // rad/s, the parent's
  double diameter;                  // m
  double mass;                      // kg
  std::size_t material;
  particle_state state; // fresh Ef by its own size, uid derived from the parent's
};

/// Specialise for a host store type; see the table above.
template <class Store> struct particle_store_traits;

template <class S>
concept ParticleStore = requires(S& s, const S& cs, typename particle_store_traits<S>::id_type id,
                                 const fragment& f) {
  requires std::regular<typename particle_store_traits<S>::id_type>;
  { particle_store_traits<S>::diameter(cs, id) } -> std::convertible_to<double>;
  { particle_store_traits<S>::mass(cs, id) } -> std::convertible_to<double>;
  { particle_store_traits<S>::position(cs, id) } -> std::same_as<Eigen::Vector3d>;
  { particle_store_traits<S>::velocity(cs, id) } -> std::same_as<Eigen::Vector3d>;
  { particle_store_traits<S>::angular_velocity(cs, id) } -> std::same_as<Eigen::Vector3d>;
  { particle_store_traits<S>::material(cs, id) } -> std::convertible_to<std::size_t>;
  { particle_store_traits<S>::state(s, id) } -> std::same_as<particle_state&>;
  { particle_store_traits<S>::remove(s, id) } -> std::same_as<void>;
  {
    particle_store_traits<S>::insert(s, f)
    } -> std::same_as<typename particle_store_traits<S>::id_type>;
};

/// One body of a contact: a particle of the store, or a piece of geometry of given stiffness.
template <class Id> struct contact_body {
  bool is_particle = false;
  Id id{};                // the particle, when is_particle
  double stiffness = 0.0; // Pa, k = Y/(1 − ν²) of the geometry, when not (eq. III.4)

  static contact_body particle(Id i) { return {true, i, 0.0}; }
  static contact_body geometry(double k) { return {false, Id{}, k}; }
};

/// A contact as the host reports it (SPEC §11). Energies at its end; force and overlap change
/// per step while a particle of it has two or more contacts.
template <class Id> struct contact_event {
  contact_body<Id> first;
  contact_body<Id> second;
  double e_norm = 0.0;                   // J, normal dissipated energy of the whole contact
  double e_tang = 0.0;                   // J, tangential dissipated energy
  Eigen::Vector3d normal{0.0, 0.0, 1.0}; // unit contact normal
  double normal_force = 0.0;             // N, this step (on_contact_step)
  double overlap_change = 0.0;           // m, δ(t) − δ(t − dt) of the whole overlap this step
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
