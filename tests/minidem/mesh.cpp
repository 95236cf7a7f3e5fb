// Moving geometry of minidem (walls.hpp; dembreak/host/mesh.hpp, stl.hpp, motion.hpp) against
// hand-computed values: STL files ASCII and binary, bad files refused by name; a sphere sliding
// over a mesh of many triangles against the analytic plane; rebounds off a mesh edge and vertex
// and off a swinging plate; a sphere on a turntable and one rolling down a tilted mesh; the
// power of a plate lifting a sphere; a mesh floor as a geometry contact for breakage.
#include "common.hpp"

#include "../../examples/minidem/scenario.hpp"

#include <dembreak/host/stl.hpp>
#include <dembreak/io/json.hpp>

#include <doctest/doctest.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

using namespace minidem;
using namespace minidem::test;
namespace host = dembreak::host;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double g = 9.81; // m/s²

/// A flat rectangular plate z = z0 over [x0, x1] × [y0, y1] of nx × ny squares, each cut into two
/// triangles along alternating diagonals (so that vertices join 4, 6 or 8 triangles).
host::triangle_mesh plate(double x0, double x1, double y0, double y1, double z0, int nx, int ny) {
  host::triangle_mesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      m.vertices.emplace_back(x0 + (x1 - x0) * i / nx, y0 + (y1 - y0) * j / ny, z0);
  const auto id = [&](int i, int j) { return std::uint32_t(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const auto a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2 == 0)
        m.triangles.push_back({a, b, c}), m.triangles.push_back({a, c, d});
      else
        m.triangles.push_back({a, b, d}), m.triangles.push_back({b, c, d});
    }
  return m;
}

/// The STL files of a mesh, written here independently of the reader.
void write_ascii(const std::filesystem::path& f, const host::triangle_mesh& m) {
  std::ofstream out(f);
  out.precision(17);
  out << "solid test\n";
  for (const auto& t : m.triangles) {
    out << "  facet normal 0 0 1\n    outer loop\n";
    for (const auto k : t)
      out << "      vertex " << m.vertices[k].x() << ' ' << m.vertices[k].y() << ' '
          << m.vertices[k].z() << '\n';
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid test\n";
}
void put32(std::ofstream& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k)
    out.put(char((v >> (8 * k)) & 0xff));
}
void write_binary(const std::filesystem::path& f, const host::triangle_mesh& m,
                  std::uint32_t count) {
  std::ofstream out(f, std::ios::binary);
  out << std::string(80, ' ');
  put32(out, count);
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k)
      put32(out, std::bit_cast<std::uint32_t>(float(k == 2)));
    for (const auto k : t)
      for (int a = 0; a < 3; ++a)
        put32(out, std::bit_cast<std::uint32_t>(float(m.vertices[k][a])));
    out.put(0), out.put(0);
  }
}

std::filesystem::path scratch_dir() {
  const auto d = std::filesystem::temp_directory_path() / "dembreak_test_mesh";
  std::filesystem::create_directories(d);
  return d;
}

/// The message of the parse_error reading f throws ("" if none).
std::string refusal(const std::filesystem::path& f) {
  try {
    (void)host::stl::read(f);
  } catch (const dembreak::parse_error& e) {
    return e.what();
  }
  return "";
}

body mesh_body(const host::triangle_mesh& m, double e, double mu) {
  body b;
  b.name = "mesh";
  b.kind = body::shape::mesh;
  b.surface = std::make_shared<const host::mesh_surface>(m, "test mesh");
  b.elastic = {youngs_modulus, poisson_ratio};
  b.restitution = e;
  b.friction = mu;
  return b;
}

/// Static Hertz overlap of a sphere of radius r resting under its weight on a wall of the test
/// material: m g = (4/3) E* √r δ^(3/2) (SPEC §13).
double resting_overlap(double r = radius) {
  const double m = density * 4.0 / 3.0 * pi * r * r * r;
  return std::pow(m * g / (4.0 / 3.0 * e_star * std::sqrt(r)), 2.0 / 3.0);
}

} // namespace

TEST_CASE("an ASCII and a binary STL of one geometry give the same mesh and contacts") {
  // Coordinates on a 1/64 grid (m), exact in float32.
  const auto m = plate(-0.25, 0.25, -0.125, 0.125, 0.0625, 8, 4);
  const auto dir = scratch_dir();
  write_ascii(dir / "plate_ascii.stl", m);
  write_binary(dir / "plate_binary.stl", m, std::uint32_t(m.triangles.size()));
  const auto a = host::stl::read(dir / "plate_ascii.stl");
  const auto b = host::stl::read(dir / "plate_binary.stl");
  CHECK(a.triangles.size() == 64);
  CHECK(a.vertices.size() == 9 * 5); // shared vertices merged: (8 + 1)(4 + 1)
  REQUIRE(a.vertices == b.vertices);
  REQUIRE(a.triangles == b.triangles);
  CHECK(host::stl::read(dir / "plate_ascii.stl", 0.001).vertices[0].x() == -0.25 * 0.001);

  const host::mesh_surface sa(a, "ascii"), sb(b, "binary");
  for (int k = 0; k < 200; ++k) { // points over, beside and under the plate
    const vec3 x(-0.3 + 0.003 * k, -0.15 + 0.0017 * k, 0.0625 + 0.02 * std::sin(k));
    const auto p = sa.closest(x, 0.05), q = sb.closest(x, 0.05);
    REQUIRE(p.has_value() == q.has_value());
    if (!p)
      continue;
    CHECK(p->distance == q->distance);
    CHECK(p->point == q->point);
    CHECK(p->triangle == q->triangle);
    // By hand: the closest point of the rectangle is x clamped to it.
    const vec3 c(std::clamp(x.x(), -0.25, 0.25), std::clamp(x.y(), -0.125, 0.125), 0.0625);
    CHECK(p->distance == doctest::Approx((x - c).norm()).epsilon(1e-12));
  }
}

TEST_CASE("bad STL files are refused, naming the file, the triangle and the fault") {
  const auto dir = scratch_dir();
  const auto m = plate(0.0, 1.0, 0.0, 1.0, 0.0, 2, 1); // 4 triangles

  write_binary(dir / "truncated.stl", m, 4);
  std::filesystem::resize_file(dir / "truncated.stl", 84 + 50 * 3 + 20);
  auto msg = refusal(dir / "truncated.stl");
  CHECK(msg.find("truncated.stl") != std::string::npos);
  CHECK(msg.find("truncated: its count says 4 triangles (284 bytes), the file has 254 bytes") !=
        std::string::npos);

  write_binary(dir / "count.stl", m, 3); // four records, the count says 3
  msg = refusal(dir / "count.stl");
  CHECK(msg.find("count.stl: binary STL with extra bytes: its count says 3 triangles") !=
        std::string::npos);

  { std::ofstream(dir / "short.stl") << "abc"; }
  CHECK(refusal(dir / "short.stl").find("short.stl: binary STL truncated: 3 bytes") !=
        std::string::npos);

  auto nan = m;
  nan.vertices[4].y() = std::numeric_limits<double>::quiet_NaN();
  write_binary(dir / "nan.stl", nan, 4);
  msg = refusal(dir / "nan.stl");
  CHECK(msg.find("nan.stl: triangle 1: vertex 3 is not finite") != std::string::npos);
  CHECK(msg.find("is not finite") != std::string::npos);
  write_ascii(dir / "nan_ascii.stl", nan);
  msg = refusal(dir / "nan_ascii.stl");
  CHECK(msg.find("nan_ascii.stl: triangle 1 (ending on line 8): vertex 3 is not finite") !=
        std::string::npos);

  auto flat = m; // triangle 3's vertices on one line
  flat.vertices.emplace_back(2.0, 0.0, 0.0);
  flat.triangles[2] = {0, 1, 6};
  write_ascii(dir / "degenerate.stl", flat);
  CHECK(refusal(dir / "degenerate.stl").find("degenerate.stl: triangle 3 is degenerate") !=
        std::string::npos);

  {
    std::ofstream out(dir / "four.stl");
    out << "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
           "vertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n";
  }
  CHECK(refusal(dir / "four.stl").find("four.stl: line 7 (triangle 1): a loop with more than 3") !=
        std::string::npos);
  {
    std::ofstream out(dir / "two.stl");
    out << "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
           "endloop\nendfacet\nendsolid x\n";
  }
  CHECK(refusal(dir / "two.stl").find("two.stl: line 6 (triangle 1): a loop with 2 vertices") !=
        std::string::npos);
  {
    std::ofstream out(dir / "cut.stl");
    out << "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n";
  }
  CHECK(refusal(dir / "cut.stl").find("the end of the file (truncated?)") != std::string::npos);
  CHECK(refusal(dir / "missing.stl").find("missing.stl: cannot read the file") !=
        std::string::npos);
}

TEST_CASE("a sphere sliding over a mesh of many triangles feels the analytic plane's force") {
  // 2 mm squares under a sphere of radius 5 mm moving diagonally, across edges and through
  // vertices, sliding (μ = 0.3) until it rolls: the force on the wall at every step equals the
  // plane's to 1e-9, with one contact throughout. Rolling begins at v = (5/7) v0 (a solid sphere
  // whose friction impulse both slows and spins it).
  const double e = 0.5, mu = 0.3, v0 = 0.5;
  auto o = options(e, mu, 0.05);
  o.gravity = {0.0, 0.0, -g};
  const vec3 start(-0.02, -0.02, radius - resting_overlap());
  const vec3 v(v0 / std::sqrt(2.0), v0 / std::sqrt(2.0), 0.0);
  engine flat({test_material()}, o), meshed({test_material()}, o);
  flat.add_body(plane_body(vec3::Zero(), {0, 0, 1}, e, mu));
  meshed.add_body(mesh_body(plate(-0.04, 0.04, -0.04, 0.04, 0.0, 40, 40), e, mu));
  for (auto* eng : {&flat, &meshed})
    eng->add_particle({.position = start, .velocity = v, .radius = radius});
  const double t_roll = 2.0 * v0 / (7.0 * mu * g); // s, when sliding stops
  const auto steps = std::size_t(1.5 * t_roll / flat.time_step());
  double worst = 0.0;
  std::size_t single = 0;
  for (std::size_t k = 0; k < steps; ++k) {
    flat.step(), meshed.step();
    const vec3 f = flat.bodies()[0].load.force, h = meshed.bodies()[0].load.force;
    worst = std::max(worst, (f - h).norm() / f.norm());
    single += meshed.contacts() == 1 ? 1 : 0;
  }
  CHECK(worst < 1e-9);
  CHECK(single == steps);
  const vec3 x = meshed.store().position[0];
  CHECK(x.x() - start.x() > 0.02); // crossed > 10 rows of triangles
  CHECK(meshed.store().velocity[0].norm() == doctest::Approx(5.0 / 7.0 * v0).epsilon(1e-3));
}

TEST_CASE("a sphere rebounds off a mesh edge and a mesh vertex along the normal, at e·v") {
  // A ridge (two faces 30° off horizontal meeting along the y axis) and a pyramid apex (four
  // such faces): a sphere sent at the edge or the apex along −n, n within the feature's normal
  // cone, leaves along n at e·v0 (no tangential slip, so friction does nothing).
  const double e = 0.6, mu = 0.5, v0 = 0.2, s = std::tan(pi / 6.0);
  host::triangle_mesh ridge;
  ridge.vertices = {{-0.02, -0.02, -0.02 * s}, {0.0, -0.02, 0.0},        {0.0, 0.02, 0.0},
                    {-0.02, 0.02, -0.02 * s},  {0.02, -0.02, -0.02 * s}, {0.02, 0.02, -0.02 * s}};
  ridge.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2}};
  host::triangle_mesh apex;
  apex.vertices = {{0.0, 0.0, 0.0},
                   {0.02, 0.02, -0.02 * s},
                   {-0.02, 0.02, -0.02 * s},
                   {-0.02, -0.02, -0.02 * s},
                   {0.02, -0.02, -0.02 * s}};
  apex.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}};
  struct shot {
    const host::triangle_mesh* mesh;
    vec3 n;
    host::surface_point::feature feature;
  };
  for (const auto& c :
       {shot{&ridge, vec3(std::sin(0.17), 0.0, std::cos(0.17)), host::surface_point::feature::edge},
        shot{&apex, vec3(0.1, 0.2, 1.0).normalized(), host::surface_point::feature::vertex}}) {
    engine eng({test_material()}, options(e, mu, 0.02));
    eng.add_body(mesh_body(*c.mesh, e, mu));
    const vec3 touch = (radius + 1e-4) * c.n; // the feature is at the origin
    eng.add_particle({.position = touch, .velocity = -v0 * c.n, .radius = radius});
    const auto s_ = eng.bodies()[0].surface->closest(touch, 2.0 * radius);
    REQUIRE(s_.has_value());
    CHECK(s_->where == c.feature);
    run_through_contact(eng);
    const vec3 v = eng.store().velocity[0];
    CHECK(v.dot(c.n) == doctest::Approx(e * v0).epsilon(2e-3));
    CHECK((v - v.dot(c.n) * c.n).norm() < 1e-6 * v0);
  }
}

TEST_CASE("a sphere hit by a swinging plate leaves at (1 + e) times the plate's velocity there") {
  // The plate x = 0 (mesh), z in [0.05, 0.15], swings about the y axis through the origin:
  // θ = A sin(2π f t − π/2), so it crosses θ = 0 at t = 1/(4f) with ω = 2π f A, where it meets
  // a sphere at rest with its surface at x = 0, height L: the plate's point there moves at
  // ω L along x (v = ω × r), constant over the contact (dω/dt = 0 at θ = 0). In the plate's
  // frame the sphere arrives at ω L and leaves at e ω L: in the lab, (1 + e) ω L.
  const double e = 0.5, mu = 0.3, A = 0.02, f = 5.0, L = 0.1;
  engine eng({test_material()}, options(e, mu, 0.05));
  host::triangle_mesh m;
  m.vertices = {{0, -0.02, 0.05}, {0, 0.02, 0.05}, {0, 0.02, 0.15}, {0, -0.02, 0.15}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  auto b = mesh_body(m, e, mu);
  b.motion.type = host::motion::kind::swing;
  b.motion.pivot = vec3::Zero();
  b.motion.axis = {0, 1, 0};
  b.motion.amplitude = A, b.motion.frequency = f, b.motion.phase = -pi / 2.0;
  eng.add_body(b);
  eng.add_particle({.position = {radius, 0.0, L}, .radius = radius});
  const std::size_t steps = run_through_contact(eng);
  CHECK(steps > 10);
  const double omega = 2.0 * pi * f * A; // rad/s
  const vec3 v = eng.store().velocity[0];
  CHECK(v.x() == doctest::Approx((1.0 + e) * omega * L).epsilon(2e-3));
  CHECK(std::abs(v.z()) < 1e-3 * v.x());
  CHECK(eng.time() == doctest::Approx(1.0 / (4.0 * f)).epsilon(0.01));
  // The work the plate did is the sphere's kinetic energy (no other body, no gravity) plus the
  // energy the contact dissipated.
  const double ke = 0.5 * eng.store().mass[0] * v.squaredNorm();
  const auto d = eng.dissipated();
  CHECK(eng.bodies()[0].load.work == doctest::Approx(ke + d.normal + d.tangential).epsilon(1e-3));
}

TEST_CASE("a sphere on a turntable (mesh) rolls with the surface's velocity at the contact") {
  // A sphere put at rest on a plate turning at Ω about the z axis, at distance ρ: friction
  // (μ g) slows the slip u = (surface − contact point) velocity at (1 + 5/2) μ g until the
  // sphere rolls, at t* = Ω ρ/(3.5 μ g); then its contact point moves with the surface and its
  // centre at (2/7) Ω ρ (m v = ∫F, (2/5) m r ω = r ∫F, v + r ω = Ω ρ).
  const double e = 0.5, mu = 0.5, Omega = 2.0, rho = 0.05;
  auto o = options(e, mu, 0.05);
  o.gravity = {0.0, 0.0, -g};
  engine eng({test_material()}, o);
  auto b = mesh_body(plate(-0.1, 0.1, -0.1, 0.1, 0.0, 10, 10), e, mu);
  b.motion.type = host::motion::kind::rotation;
  b.motion.axis = {0, 0, 1};
  b.motion.angular_velocity = Omega;
  eng.add_body(b);
  eng.add_particle({.position = {rho, 0.0, radius - resting_overlap()}, .radius = radius});
  const double t_stick = Omega * rho / (3.5 * mu * g);
  while (eng.time() < 3.0 * t_stick)
    eng.step();
  const auto& p = eng.store();
  const vec3 x = p.position[0], v = p.velocity[0];
  CHECK(v.norm() == doctest::Approx(2.0 / 7.0 * Omega * rho).epsilon(2e-3));
  const vec3 q(x.x(), x.y(), 0.0); // the contact point
  const vec3 contact = v + p.angular_velocity[0].cross(q - x);
  const vec3 surface = vec3(0, 0, Omega).cross(q);
  CHECK((contact - surface).norm() < 0.01 * Omega * rho);
}

TEST_CASE("a plate lifting a sphere at constant speed gives it power F·v = m g u") {
  // A plate (plane in translation, and a mesh) moving up at u carries a sphere resting on it:
  // the force on the sphere is its weight m g, the power the plate gives it m g u, the work
  // after the start-up transient m g u Δt.
  const double e = 0.5, mu = 0.5, u = 0.05;
  auto o = options(e, mu, 0.05);
  o.gravity = {0.0, 0.0, -g};
  for (const bool meshed : {false, true}) {
    engine eng({test_material()}, o);
    auto b = meshed ? mesh_body(plate(-0.02, 0.02, -0.02, 0.02, 0.0, 4, 4), e, mu)
                    : plane_body(vec3::Zero(), {0, 0, 1}, e, mu);
    b.motion.type = host::motion::kind::translation;
    b.motion.velocity = {0.0, 0.0, u};
    eng.add_body(b);
    eng.add_particle({.position = {0.001, 0.002, radius - resting_overlap()},
                      .velocity = {0.0, 0.0, u},
                      .radius = radius});
    const double w = eng.store().mass[0] * g;
    eng.run(2000);
    const double t0 = eng.time(), work0 = eng.bodies()[0].load.work;
    eng.run(2000);
    const auto& load = eng.bodies()[0].load;
    CHECK(load.power == doctest::Approx(w * u).epsilon(1e-3));
    CHECK(-load.force.z() == doctest::Approx(w).epsilon(1e-3));
    CHECK(load.work - work0 == doctest::Approx(w * u * (eng.time() - t0)).epsilon(1e-3));
    // About the origin: the force −w ẑ at the contact point (x, y, z) gives (−y w, x w, 0).
    const vec3 x = eng.store().position[0];
    CHECK(load.torque.x() == doctest::Approx(-x.y() * w).epsilon(1e-3));
    CHECK(load.torque.y() == doctest::Approx(x.x() * w).epsilon(1e-3));
  }
}

TEST_CASE("scenario walls: a mesh with a swing, a plane with a rotation, and their errors") {
  const auto dir = scratch_dir();
  write_ascii(dir / "jaw.stl", plate(0.0, 100.0, 0.0, 50.0, 0.0, 2, 1)); // mm
  const auto scenario = [&](const std::string& walls) {
    std::ofstream(dir / "walls.json")
        << R"({"materials": [{"file": ")" MINIDEM_SOURCE_DIR
           R"(/examples/materials/copper_ore.json"}], "walls": )"
        << walls
        << R"(, "particles": [{"type": "list", "particles": [{"position": [0.01, 0.01, 0.01],
              "radius": 0.005}]}], "run": {"steps": 10}})";
    return dir / "walls.json";
  };
  const auto s = scenario::read(scenario(
      R"([{"name": "jaw", "mesh": "jaw.stl", "scale": 0.001, "motion": {"type": "swing",
          "pivot": [0, 0, 0.2], "axis": [0, 2, 0], "amplitude": 0.02, "frequency": 5,
          "phase": 0.5}}, {"name": "disc", "point": [0, 0, 0], "normal": [0, 0, 1],
          "motion": {"type": "rotation", "pivot": [0, 0, 0], "axis": [0, 0, 1],
          "angular_velocity": 3}}])"));
  REQUIRE(s.bodies.size() == 2);
  CHECK(s.bodies[0].kind == body::shape::mesh);
  CHECK(s.bodies[0].surface->upper().x() == doctest::Approx(0.1));
  CHECK(s.bodies[0].motion.type == host::motion::kind::swing);
  CHECK(s.bodies[0].motion.amplitude == 0.02);
  CHECK(s.bodies[1].motion.angular_velocity == 3.0);
  auto eng = scenario::build(s);
  CHECK(eng.bodies()[0].motion.axis == vec3(0, 1, 0)); // made unit
  // At t = 0 the jaw has turned by A sin φ about the pivot.
  CHECK(eng.bodies()[0].pose.angle == doctest::Approx(0.02 * std::sin(0.5)));
  eng.run(10);

  const auto refused = [&](const std::string& walls) {
    try {
      (void)scenario::read(scenario(walls));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(refused(R"([{"mesh": "jaw.stl", "motion": {"type": "wobble"}}])")
            .find("one of fixed, translation, rotation, swing (got 'wobble')") !=
        std::string::npos);
  CHECK(refused(R"([{"point": [0,0,0], "normal": [0,0,1], "velocity": [0,0,1],
                     "motion": {"type": "fixed"}}])")
            .find("motion") != std::string::npos);
  CHECK(refused(R"([{"mesh": "jaw.stl", "motion": {"type": "swing", "pivot": [0,0,0],
                     "axis": [0,1,0], "amplitude": 4, "frequency": 5}}])")
            .find("amplitude") != std::string::npos);
  CHECK(refused(R"([{"mesh": "nothere.stl"}])").find("nothere.stl: cannot read the file") !=
        std::string::npos);
}

TEST_CASE("a mesh wall is a geometry contact for the breakage model, as the analytic plane") {
  // A weak ore particle thrown at a floor made of triangles breaks exactly as on the plane:
  // same events, same effective energies (SPEC §3: the wall's stiffness in E_ef), same damage.
  auto ore = dembreak::io::read_material(MINIDEM_SOURCE_DIR "/examples/materials/copper_ore.json");
  ore.fracture_energy.e_inf = 60.0; // J/kg
  const material m{
      ore.name, *ore.density, {ore.elastic->youngs_modulus, ore.elastic->poisson_ratio}};
  const double r = 0.01, v = 40.0;
  std::vector<dembreak::event_log> logs;
  std::vector<std::size_t> broken;
  for (const bool meshed : {false, true}) {
    engine eng({m}, options(0.5, 0.5, 0.05));
    eng.enable_breakage({ore}, {.seed = 5, .min_size = 0.004});
    auto b = meshed ? mesh_body(plate(-0.1, 0.1, -0.1, 0.1, 0.0, 20, 20), 0.5, 0.5)
                    : plane_body(vec3::Zero(), {0, 0, 1}, 0.5, 0.5);
    b.elastic = {2.1e11, 0.3};
    eng.add_body(b);
    eng.add_particle({.position = {0.003, 0.004, r + 1e-5}, .velocity = {0, 0, -v}, .radius = r});
    eng.run(4000);
    broken.push_back(eng.broken());
    logs.push_back(eng.model()->log());
  }
  CHECK(broken[0] >= 1);
  CHECK(broken[1] == broken[0]);
  REQUIRE(logs[1].breakages.size() == logs[0].breakages.size());
  REQUIRE(logs[1].damages.size() == logs[0].damages.size());
  for (std::size_t k = 0; k < logs[0].breakages.size(); ++k)
    CHECK(logs[1].breakages[k].e_ef == doctest::Approx(logs[0].breakages[k].e_ef).epsilon(1e-9));
  for (std::size_t k = 0; k < logs[0].damages.size(); ++k)
    CHECK(logs[1].damages[k].damage == doctest::Approx(logs[0].damages[k].damage).epsilon(1e-9));
}

TEST_CASE("a sphere rolls down a tilted mesh at (5/7) g sin α, over its edges") {
  // A solid sphere on an incline α with friction enough to roll (μ ≥ (2/7) tan α) accelerates at
  // a = (5/7) g sin α down the slope (m a = m g sin α − F, (2/5) m r² α̇ = F r, a = r α̇), whatever
  // the triangles under it; put at rest with the overlap its weight's normal part m g cos α makes.
  const double e = 0.5, mu = 0.5, alpha = 20.0 * pi / 180.0, t_end = 0.1;
  auto m = plate(-0.03, 0.03, -0.01, 0.01, 0.0, 30, 10); // 2 mm squares
  const Eigen::AngleAxisd tilt(alpha, vec3(0, 1, 0));    // +x turns downhill
  for (auto& v : m.vertices)
    v = tilt * v;
  auto o = options(e, mu, 0.05);
  o.gravity = {0.0, 0.0, -g};
  engine eng({test_material()}, o);
  eng.add_body(mesh_body(m, e, mu));
  const vec3 n = tilt * vec3(0, 0, 1), down = tilt * vec3(1, 0, 0); // normal, downhill
  REQUIRE(down.z() < 0.0);
  const double delta = std::pow(std::cos(alpha), 2.0 / 3.0) * resting_overlap();
  eng.add_particle({.position = (radius - delta) * n + 0.02 * -down, .radius = radius});
  while (eng.time() < t_end)
    eng.step();
  const vec3 v = eng.store().velocity[0];
  const double expected = 5.0 / 7.0 * g * std::sin(alpha) * eng.time();
  CHECK(v.dot(down) == doctest::Approx(expected).epsilon(5e-3));
  CHECK((v - v.dot(down) * down).norm() < 1e-3 * expected);
  CHECK(eng.contacts() == 1);
}

TEST_CASE("a bed pushed by a swinging mesh plate is bit-identical on 1 and 2 threads") {
  // 2000 spheres in blocks of 512 ids on a mesh floor, a mesh plate swinging into them: the
  // walls' loads and the particles do not depend on the thread count.
  const auto run = [](int threads) {
    auto o = options(0.5, 0.5, 0.05, threads);
    o.gravity = {0.0, 0.0, -g};
    o.block_size = 512;
    engine eng({test_material()}, o);
    eng.add_body(mesh_body(plate(-0.01, 0.3, -0.01, 0.2, 0.0, 31, 21), 0.5, 0.5));
    host::triangle_mesh m;
    m.vertices = {{0, -0.01, 0}, {0, 0.2, 0}, {0, 0.2, 0.1}, {0, -0.01, 0.1}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    auto jaw = mesh_body(m, 0.5, 0.5);
    jaw.name = "jaw";
    jaw.motion.type = host::motion::kind::swing;
    jaw.motion.pivot = {0, 0, 0.3};
    jaw.motion.axis = {0, -1, 0};
    jaw.motion.amplitude = 0.05, jaw.motion.frequency = 20.0, jaw.motion.phase = 0.0;
    eng.add_body(jaw);
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20; ++j)
        for (int k = 0; k < 5; ++k)
          eng.add_particle({.position = {0.008 + 0.0104 * i, 0.0104 * j, 0.0051 + 0.0104 * k},
                            .radius = radius});
    eng.run(700);
    std::vector<vec3> out(eng.store().position.begin(), eng.store().position.end());
    for (const auto& b : eng.bodies())
      out.insert(out.end(), {b.load.force, b.load.torque, vec3(b.load.power, b.load.work, 0)});
    return out;
  };
  const auto one = run(1), two = run(2);
  REQUIRE(one.size() == two.size());
  CHECK(std::memcmp(one.data(), two.data(), one.size() * sizeof(vec3)) == 0);
  CHECK(one[one.size() - 1].y() > 0.0); // the jaw did work
}
