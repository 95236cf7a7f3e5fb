// Tests of concepts.hpp: what satisfies ParticleStore, BatchParticleStore and ContactCloser, and
// what does not.
#include <dembreak/concepts.hpp>

#include <doctest/doctest.h>

#include "vector_store.hpp"

using namespace dembreak;

// A store whose traits lack operation `Missing` (0..9 in the order of the concept's table).
template <int Missing> struct incomplete_store { particle_state state; };

template <int Missing> struct dembreak::particle_store_traits<incomplete_store<Missing>> {
  using S = incomplete_store<Missing>;
  using id_type = int;
  static double diameter(const S&, int) requires(Missing != 0) { return 0.01; }
  static double mass(const S&, int) requires(Missing != 1) { return 1.0; }
  static Eigen::Vector3d position(const S&, int) requires(Missing != 2) { return {}; }
  static Eigen::Vector3d velocity(const S&, int) requires(Missing != 3) { return {}; }
  static Eigen::Vector3d angular_velocity(const S&, int) requires(Missing != 4) { return {}; }
  static std::size_t material(const S&, int) requires(Missing != 5) { return 0; }
  static particle_state& state(S& s, int) requires(Missing != 6) { return s.state; }
  static void remove(S&, int) requires(Missing != 7) {}
  static int insert(S&, const planned_fragment<int>&) requires(Missing != 8) { return 0; }
};

// Position as an Eigen expression instead of a concrete vector does not qualify either.
struct expression_store {
  particle_state state;
};
template <>
struct dembreak::particle_store_traits<expression_store>
    : particle_store_traits<incomplete_store<9>> {
  using S = expression_store;
  static auto position(const S&, int) { return Eigen::Vector3d::Zero(); }
};

static_assert(ParticleStore<test::vector_store>);
static_assert(ParticleStore<incomplete_store<9>>); // nothing missing
static_assert(!ParticleStore<incomplete_store<0>>);
static_assert(!ParticleStore<incomplete_store<1>>);
static_assert(!ParticleStore<incomplete_store<2>>);
static_assert(!ParticleStore<incomplete_store<3>>);
static_assert(!ParticleStore<incomplete_store<4>>);
static_assert(!ParticleStore<incomplete_store<5>>);
static_assert(!ParticleStore<incomplete_store<6>>);
// remove and insert are needed only by stores that apply a plan one particle at a time.
static_assert(ParticleStore<incomplete_store<7>> && !BatchParticleStore<incomplete_store<7>>);
static_assert(ParticleStore<incomplete_store<8>> && !BatchParticleStore<incomplete_store<8>>);
static_assert(BatchParticleStore<incomplete_store<9>> && BatchParticleStore<test::vector_store>);
static_assert(!ParticleStore<expression_store>);
static_assert(!ParticleStore<int>); // no traits at all

// A closer ends contacts of some particles and says whether another round is needed.
struct good_closer {
  bool close(std::span<const int>, contact_sink<int>) { return false; }
};
struct closer_of_one { // one particle at a time is not the protocol
  bool close(int, contact_sink<int>) { return false; }
};
struct closer_without_sink {
  bool close(std::span<const int>) { return false; }
};
static_assert(ContactCloser<good_closer, int>);
static_assert(ContactCloser<no_open_contacts<int>, int>);
static_assert(!ContactCloser<closer_of_one, int>);
static_assert(!ContactCloser<closer_without_sink, int>);
static_assert(!ContactCloser<good_closer, long>); // ids of another type

TEST_CASE("contact_body: particle, remote and geometry bodies") {
  const auto p = contact_body<int>::particle(4);
  const auto r = contact_body<int>::remote(2, 77);
  const auto g = contact_body<int>::geometry(236e9);
  CHECK((p.is_particle() && !p.is_remote() && !p.is_geometry() && p.id == 4));
  CHECK((r.is_remote() && r.material == 2 && r.sibling_group == 77));
  CHECK((g.is_geometry() && g.stiffness == 236e9));
}

TEST_CASE("contact_sink calls the callable it refers to") {
  int calls = 0;
  double energy = 0.0;
  auto f = [&](const contact_event<int>& e) {
    ++calls;
    energy += e.e_norm;
  };
  const contact_sink<int> sink(f);
  sink({.e_norm = 1.5});
  sink({.e_norm = 2.0});
  CHECK(calls == 2);
  CHECK(energy == 3.5);
}

TEST_CASE("side_state_store keeps one state per host id") {
  side_state_store<long> side;
  side[7].fracture_energy = 3.0;
  side[9].uid = 4;
  CHECK(side[7].fracture_energy == 3.0);
  CHECK(side.size() == 2);
  side.erase(7);
  CHECK(side.size() == 1);
  CHECK(side[7].fracture_energy == 0.0);
}
