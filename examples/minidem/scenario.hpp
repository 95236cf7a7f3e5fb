// Scenario files of minidem (JSON; README of examples/minidem is this header). Unknown keys and
// out-of-range values are errors that name the file and the key (dembreak::io::json_object).
//
// {
//   "materials": [{"file": "../materials/copper_ore.json"}],   paths relative to the scenario
//   "contact": {"restitution": 0.5, "friction": 0.5,           particle–particle
//               "overlap_baseline": true},                      fragments start force-free
//                                                  (the initial particles' overlaps are real)
//   "gravity": [0, 0, -9.81],
//   "time_step": {"rayleigh_fraction": 0.05} | {"dt": 1e-5},
//   "skin": 0.001,                                               m
//   "bounds": {"min": [x, y, z], "max": [x, y, z]},              optional: leaving it = lost
//   "walls": [{"name": "floor", "point": [0,0,0], "normal": [0,0,1],
//              "velocity": [0,0,0], "travel": 0.01,              optional: a piston
//              "youngs_modulus": 2.1e11, "poisson_ratio": 0.3, "restitution": 0.5,
//              "friction": 0.5},
//             {"name": "jaw", "mesh": "../geometry/jaw.stl",    a triangle mesh (STL, ASCII or
//              "scale": 0.001,                 binary; path relative to the scenario; scale:
//                                              coordinates × scale, e.g. 0.001 for mm; one
//                                              contact per sphere and surface at its closest
//                                              point, dembreak/host/mesh.hpp)
//              "motion": {"type": "swing", "pivot": [x, y, z], "axis": [..],
//                         "amplitude": 0.02, "frequency": 5, "phase": 0},
//              contact constants as above}],
//            "motion" (a plane without "velocity", or a mesh; dembreak/host/motion.hpp; the
//            geometry given is the reference pose, at θ = 0 and no translation):
//              {"type": "fixed"} (the default),
//              {"type": "translation", "velocity": [..] m/s, "travel": m (optional: it stops)},
//              {"type": "rotation", "pivot": [..] m, "axis": [..], "angular_velocity": rad/s},
//              {"type": "swing", "pivot": [..] m, "axis": [..], "amplitude": rad,
//               "frequency": Hz, "phase": rad}: θ(t) = amplitude sin(2π frequency t + phase)
//            about the axis through the pivot (right-handed). The wall's velocity at the contact
//            point, v + ω × (x − pivot), enters the contact law; each wall (plane or mesh)
//            reports its force, torque about the pivot (else the origin) and power
//            Σ F·v in walls.csv, and its work on the particles in summary.json ("walls").
//   "impactors": [{"name": "ball", "centre": [..], "radius": 0.05, "density": 7850,
//                  "velocity": [..], "youngs_modulus": .., "poisson_ratio": .., "restitution": ..,
//                  "friction": ..}],
//   "particles": [{"type": "lattice", "origin": [..], "counts": [nx, ny, nz], "spacing": 0.011,
//                  "radius": 0.005 | "radius_range": [0.0095, 0.0112] (uniform per particle),
//                  "align": "centre" | "bottom" (origin z is the particles' lowest point),
//                  "jitter": 0.0, "velocity": [..], "material": 0, "seed": 1,
//                  "ball": {"radius": 0.04, "density": 7850, "gap": 0.0005,
//                           "specific_energy": 900, contact constants as impactors}},
//                  (a drop-weight ball per particle, "gap" above it along gravity, arriving
//                  with kinetic energy specific_energy (J/kg) × the particle's mass)
//                 {"type": "list", "particles": [{"position": [..], "radius": .., "velocity": [..],
//                  "material": 0}]},
//                 {"type": "lammps_data", "file": "bed.data", "material": 0}],
//   "feed": {"rate": 0.5,                                       kg/s (feed.hpp)
//            "classes": [{"lower": 0.025, "upper": 0.0315, "mass_fraction": 0.5}, ..],
//                       diameters (m); mass fractions, normalised to sum 1
//            | "sizes": [0.03, 0.04, ..],                       diameters taken in turn
//            "within": "log" | "uniform",   sizes inside a class: uniform in log d (default) or d
//            "box": {"min": [..], "max": [..]},             where particles enter (m), touching
//                   nothing; when no room is left the feed waits and says so on stderr
//            "velocity": [0, 0, 0], "material": 0, "seed": 1,
//            "start": 0, "stop": 1e300 (s), "attempts": 100 (positions tried per step)},
//            with "feed", "particles" may be absent or empty
//   "discharge": {"box": {"min": [..], "max": [..]}            particles whose centre enters
//                 | "below": {"point": [..], "normal": [..]},   the region leave as product
//                 "measure_from": 0},   s: throughput, power and specific energy are measured
//                 from then (discharge.hpp; product.csv, and in summary.json "throughput" t/h,
//                 "power" W, "specific_energy" kWh/t, "product_p80" m, "window", and under
//                 "mass": "feed", "product", "hold_up", "banked", "lost", "ledger_residual")
//   "run": {"steps": 1000} | {"time": 0.01}, optional "warmup": 500 (untimed steps first),
//   "cycles": {"count": 10, "period": 3e-4},  instead of "run": repeated impacts; at the end of
//                  each period fragments are removed and the surviving original particles are
//                  put back where they started, with their initial velocities (SPEC §12 IV.2)
//   "output": {"every": 100, "csv": true, "vtk": true, "lammps_data": false,
//              "history": 0,  steps between rows of history.csv (0: none)
//              "checkpoint": 0},  steps between checkpoints (0: none): DIR/checkpoint holds the
//                  whole state, written atomically; `minidem resume DIR/checkpoint --out DIR2`
//                  continues the run to its end with the same results (README "Checkpoint and
//                  resume")
//   "breakage": {"enabled": true, "seed": 1, "min_size": 0.0, "min_relative_size": 0.0,
//                "sibling_coefficient": 0.2, "families_per_t10": 100,
//                "family_batch_size": 10, "family_batch_tolerance": 0.05,  (SPEC §7)
//                "family_rule": "capped" | "batch" | "weighted",  capped (the default):
//                single families at most their parent's mass, weights that keep the class
//                means; weighted: the same without the cap; batch: SPEC §7 (docs/families.md;
//                family_batch_size only with batch)
//                "mass_balance": "fines_bank" | "to_finest" | "discard",
//                "keep_surplus": false,  true: a family heavier than its parent is kept (SPEC §8)
//                "compression_trigger": "stressing_event" | "threshold" | "end_of_loading",
//                (SPEC §10, docs/stressing_events.md)
//                "stroke_end": "unloading" | "contacts", "stroke_unload_fraction": 0.25,
//                ...}  besides "enabled", any option of dembreak/io/options.hpp, by the names
//                of docs/embedding.md (the same as fix dembreak's keywords and dembreak-calc's
//                flags): c_n, c_t, e_min, k_steel, ratio, classes, t10_step, selection, ...
// }
// With "breakage" absent or "enabled": false, minidem is a plain DEM.
#pragma once

#include <dembreak/host/mesh.hpp>
#include <dembreak/host/stl.hpp>
#include <dembreak/io/json.hpp>
#include <dembreak/io/options.hpp>

#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <unistd.h>

#include "discharge.hpp"
#include "engine.hpp"
#include "feed.hpp"
#include "lammps_data.hpp"

namespace minidem::scenario {

using dembreak::io::json_object;

struct output_options {
  std::size_t every = 0;      // steps between snapshots (0: only the last)
  std::size_t history = 0;    // steps between rows of history.csv (0: none)
  std::size_t checkpoint = 0; // steps between checkpoints, DIR/checkpoint (0: none)
  bool csv = true, vtk = true, lammps = false;
};

/// Memory a particle takes in a run (bytes): an upper estimate of its share of the particle
/// arrays, the neighbour list and contact histories and the breakage state.
inline constexpr std::size_t bytes_per_particle = 2048;

/// The most particles a scenario may have: what this machine's physical memory holds at
/// bytes_per_particle each (checked before anything is allocated).
[[nodiscard]] inline std::size_t max_particles() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  const double memory = pages > 0 && page > 0 ? double(pages) * double(page) : 0x1p34;
  return static_cast<std::size_t>(memory / double(bytes_per_particle));
}

struct scenario {
  std::vector<dembreak::material> materials;
  engine_options engine;
  std::vector<body> bodies;
  std::vector<particle_init> particles;
  std::size_t steps = 0;
  std::optional<double> duration; // s, instead of steps
  std::size_t warmup = 0;         // steps run before the timed ones (not in wall_time)
  std::size_t cycles = 0;         // repeated impacts: number of periods (0: none)
  double cycle_period = 0.0;
  output_options output;
  bool breakage = false;
  dembreak::model_options model;
  dembreak::mass_balance::selectable mass_balance;
  vec3 box_lo = vec3::Zero(), box_hi = vec3::Zero(); // for LAMMPS output
  std::optional<feed_options> feed;                  // feed.hpp
  std::optional<discharge_options> discharge;        // discharge.hpp
};

namespace detail {

using dembreak::io::json_detail::shown;

/// Three numbers, each within ±coordinate_limit (positions in m, velocities in m/s, ...).
inline vec3 vector3(const json_object& o, std::string_view key, std::optional<vec3> fallback = {}) {
  if (!o.has(key)) {
    if (fallback)
      return *fallback;
    o.fail(key, "an array of three numbers (the key is missing)");
  }
  const auto v = o.array<double>(key);
  if (v.size() != 3 || !(std::abs(v[0]) <= coordinate_limit && std::abs(v[1]) <= coordinate_limit &&
                         std::abs(v[2]) <= coordinate_limit))
    o.fail(key, "an array of three numbers, each within ±" +
                    dembreak::io::json_detail::shown(coordinate_limit));
  return {v[0], v[1], v[2]};
}

/// A number in [lo, hi] (or (lo, hi] when open_lo).
inline double ranged(const json_object& o, std::string_view key, double lo, double hi,
                     std::optional<double> fallback = {}, bool open_lo = false) {
  const double v = fallback && !o.has(key) ? *fallback : o.number(key);
  if (!std::isfinite(v) || v > hi || v < lo || (open_lo && v == lo))
    o.fail(key, "a number in " + std::string(open_lo ? "(" : "[") + shown(lo) + ", " + shown(hi) +
                    "], got " + shown(v));
  return v;
}

inline std::size_t count(const json_object& o, std::string_view key, double hi,
                         std::optional<double> fallback = {}) {
  const double v = ranged(o, key, 0.0, hi, fallback);
  if (v != std::floor(v))
    o.fail(key, "a whole number");
  return static_cast<std::size_t>(v);
}

inline bool flag(const json_object& o, std::string_view key, bool fallback) {
  const auto& v = o.member(key);
  if (v.is_null())
    return fallback;
  if (!v.is_boolean())
    o.fail(key, "true or false");
  return v.get<bool>();
}

inline json_object element(const json_object& parent, std::string_view key,
                           const nlohmann::json& item, std::size_t k, const std::string& source) {
  (void)parent;
  return {item, source, std::string(key) + "[" + std::to_string(k) + "]"};
}

constexpr double huge = 1e300;

inline void read_contact_constants(const json_object& o, body& b) {
  b.elastic.youngs_modulus = ranged(o, "youngs_modulus", 0.0, huge, 2.1e11, true);
  b.elastic.poisson_ratio = ranged(o, "poisson_ratio", -0.999, 0.499, 0.3);
  b.restitution = ranged(o, "restitution", 0.0, 1.0, 0.5, true);
  b.friction = ranged(o, "friction", 0.0, huge, 0.5);
}

/// A steel-ball body from its radius, density and contact constants (centre and velocity unset).
inline body impactor(const json_object& w, const std::string& fallback_name) {
  body b;
  b.kind = body::shape::sphere;
  b.name = w.has("name") ? w.string("name") : fallback_name;
  b.ball.radius = ranged(w, "radius", 0.0, coordinate_limit, {}, true);
  const double rho = ranged(w, "density", 0.0, huge, 7850.0, true);
  b.ball.mass = rho * 4.0 / 3.0 * std::numbers::pi * std::pow(b.ball.radius, 3);
  read_contact_constants(w, b);
  return b;
}

/// A wall's "motion" object (see the top of this header).
inline dembreak::host::motion read_motion(const json_object& m) {
  using kind = dembreak::host::motion::kind;
  dembreak::host::motion out;
  const std::string type = m.string("type");
  if (type == "fixed") {
    m.allow_only({"type"});
  } else if (type == "translation") {
    m.allow_only({"type", "velocity", "travel"});
    out.type = kind::translation;
    out.velocity = vector3(m, "velocity");
    out.travel = ranged(m, "travel", 0.0, huge, huge, true);
  } else if (type == "rotation" || type == "swing") {
    out.pivot = vector3(m, "pivot");
    out.axis = vector3(m, "axis");
    if (!(out.axis.norm() > 0.0))
      m.fail("axis", "a non-zero vector");
    if (type == "rotation") {
      m.allow_only({"type", "pivot", "axis", "angular_velocity"});
      out.type = kind::rotation;
      out.angular_velocity = ranged(m, "angular_velocity", -huge, huge);
    } else {
      m.allow_only({"type", "pivot", "axis", "amplitude", "frequency", "phase"});
      out.type = kind::swing;
      out.amplitude = ranged(m, "amplitude", 0.0, std::numbers::pi, {}, true);
      out.frequency = ranged(m, "frequency", 0.0, huge, {}, true);
      out.phase = ranged(m, "phase", -huge, huge, 0.0);
    }
  } else {
    m.fail("type", "one of fixed, translation, rotation, swing (got '" + type + "')");
  }
  return out;
}

/// A box {"min": [..], "max": [..]} with min < max.
inline std::pair<vec3, vec3> box(const json_object& o, std::string_view key) {
  const auto b = o.object(key);
  b.allow_only({"min", "max"});
  const vec3 lo = vector3(b, "min"), hi = vector3(b, "max");
  if (!(lo.array() < hi.array()).all())
    o.fail(key, "a box with min < max on every axis");
  return {lo, hi};
}

/// "feed" and "discharge" (see the top of this header).
inline void read_flow(const json_object& top, const std::string& src, scenario& s) {
  const double nm = double(s.materials.size()) - 1.0;
  if (top.has("feed")) {
    const auto f = top.object("feed");
    f.allow_only({"rate", "classes", "sizes", "within", "box", "velocity", "material", "seed",
                  "start", "stop", "attempts"});
    feed_options o;
    o.rate = ranged(f, "rate", 0.0, huge, {}, true);
    if (f.has("classes") == f.has("sizes"))
      f.fail("classes", "either \"classes\" or \"sizes\"");
    if (f.has("sizes")) {
      for (const double d : f.array<double>("sizes"))
        if (!(d > 0.0 && d <= coordinate_limit))
          f.fail("sizes", "diameters > 0 (m), got " + shown(d));
        else
          o.sizes.push_back(d);
      if (o.sizes.empty())
        f.fail("sizes", "a non-empty array of diameters (m)");
    } else {
      const auto& list = f.member("classes");
      if (!list.is_array() || list.empty())
        f.fail("classes", "a non-empty array of {\"lower\", \"upper\", \"mass_fraction\"}");
      double total = 0.0;
      for (std::size_t k = 0; k < list.size(); ++k) {
        const json_object c(list[k], src, "feed.classes[" + std::to_string(k) + "]");
        c.allow_only({"lower", "upper", "mass_fraction"});
        size_class sc;
        sc.lower = ranged(c, "lower", 0.0, coordinate_limit, {}, true);
        sc.upper = ranged(c, "upper", sc.lower, coordinate_limit, {}, true);
        sc.mass_fraction = ranged(c, "mass_fraction", 0.0, 1.0);
        total += sc.mass_fraction;
        o.classes.push_back(sc);
      }
      if (!(total > 0.0))
        f.fail("classes", "mass fractions that sum to more than 0");
    }
    const std::string within = f.has("within") ? f.string("within") : "log";
    if (within != "log" && within != "uniform")
      f.fail("within", "\"log\" or \"uniform\" (got '" + within + "')");
    o.log_uniform = within == "log";
    std::tie(o.lo, o.hi) = box(f, "box");
    o.velocity = vector3(f, "velocity", vec3::Zero());
    o.material = std::uint32_t(count(f, "material", nm, 0));
    o.seed = count(f, "seed", 1e15, 1);
    o.start = ranged(f, "start", 0.0, huge, 0.0);
    o.stop = ranged(f, "stop", o.start, huge, huge);
    o.attempts = count(f, "attempts", 1e9, 100);
    if (o.attempts < 1)
      f.fail("attempts", "a whole number >= 1");
    double largest = 0.0;
    for (const double d : o.sizes)
      largest = std::max(largest, d);
    for (const auto& c : o.classes)
      largest = std::max(largest, c.upper);
    if (!(largest < (o.hi - o.lo).minCoeff()))
      f.fail("box", "a box wider than the largest size (" + shown(largest) + " m) on every axis");
    s.feed = o;
  }
  if (top.has("discharge")) {
    const auto d = top.object("discharge");
    d.allow_only({"box", "below", "measure_from"});
    discharge_options o;
    if (d.has("box") == d.has("below"))
      d.fail("box", "either \"box\" or \"below\"");
    if (d.has("box")) {
      std::tie(o.lo, o.hi) = box(d, "box");
    } else {
      const auto b = d.object("below");
      b.allow_only({"point", "normal"});
      o.below_plane = true;
      o.point = vector3(b, "point");
      o.normal = vector3(b, "normal");
      if (!(o.normal.norm() > 0.0))
        b.fail("normal", "a non-zero vector");
    }
    o.measure_from = ranged(d, "measure_from", 0.0, huge, 0.0);
    s.discharge = o;
  }
}

} // namespace detail

/// The JSON of a scenario file after `sets` ("/json/pointer=VALUE", VALUE in JSON), each
/// replacing one value, e.g. "/particles/0/ball/specific_energy=900".
[[nodiscard]] inline nlohmann::json load(const std::filesystem::path& file,
                                         const std::vector<std::string>& sets = {}) {
  auto j = dembreak::io::read_json(file);
  for (const auto& set : sets) {
    const auto eq = set.find('=');
    try {
      if (eq == std::string::npos)
        throw std::invalid_argument("no '='");
      j[nlohmann::json::json_pointer(set.substr(0, eq))] =
          nlohmann::json::parse(set.substr(eq + 1));
    } catch (const std::exception& e) {
      throw std::invalid_argument(file.string() + ": --set '" + set +
                                  "' is not /json/pointer=JSON-value (" + e.what() + ")");
    }
  }
  return j;
}

namespace detail {
[[nodiscard]] inline scenario read_checked(const std::filesystem::path& file,
                                           const nlohmann::json& j);
}

/// The scenario of JSON `j` (as load gives it), its paths relative to `file`'s directory, which
/// names it in errors (minidem resume: the scenario kept in a checkpoint).
[[nodiscard]] inline scenario from_json(const std::filesystem::path& file,
                                        const nlohmann::json& j) {
  try {
    return detail::read_checked(file, j);
  } catch (const std::bad_alloc&) {
    throw dembreak::parse_error(file.string() + ": out of memory while reading the scenario");
  }
}

/// Reads a scenario file, with `sets` applied first (see load). Errors name the file and key.
[[nodiscard]] inline scenario read(const std::filesystem::path& file,
                                   const std::vector<std::string>& sets = {}) {
  try {
    return detail::read_checked(file, load(file, sets));
  } catch (const std::bad_alloc&) {
    throw dembreak::parse_error(file.string() + ": out of memory while reading the scenario");
  }
}

/// The scenario of `file` (read).
[[nodiscard]] inline scenario detail::read_checked(const std::filesystem::path& file,
                                                   const nlohmann::json& j) {
  using namespace detail;
  const std::string src = file.string();
  const auto dir = file.parent_path();
  const json_object top(j, src, "");
  top.allow_only({"materials", "contact", "gravity", "time_step", "skin", "bounds", "walls",
                  "impactors", "particles", "run", "cycles", "output", "breakage", "threads",
                  "feed", "discharge"});
  scenario s;

  const auto& mats = top.member("materials");
  if (!mats.is_array() || mats.empty())
    top.fail("materials", "a non-empty array of {\"file\": ...}");
  for (std::size_t k = 0; k < mats.size(); ++k) {
    const auto m = element(top, "materials", mats[k], k, src);
    m.allow_only({"file"});
    auto mat = dembreak::io::read_material(dir / m.string("file"));
    if (!mat.density || !mat.elastic)
      m.fail("file", "a material with 'density' and 'elastic'");
    s.materials.push_back(std::move(mat));
  }
  const double nm = double(s.materials.size()) - 1.0;

  if (top.has("contact")) {
    const auto c = top.object("contact");
    c.allow_only({"restitution", "friction", "overlap_baseline"});
    s.engine.restitution = ranged(c, "restitution", 0.0, 1.0, 0.5, true);
    s.engine.friction = ranged(c, "friction", 0.0, huge, 0.5);
    s.engine.overlap_baseline = flag(c, "overlap_baseline", true);
  }
  s.engine.gravity = vector3(top, "gravity", vec3(0.0, 0.0, -9.81));
  if (top.has("time_step")) {
    const auto t = top.object("time_step");
    t.allow_only({"rayleigh_fraction", "dt"});
    if (t.has("dt"))
      s.engine.time_step = ranged(t, "dt", 0.0, 1.0, {}, true);
    s.engine.rayleigh_fraction = ranged(t, "rayleigh_fraction", 0.0, 1.0, 0.05, true);
  }
  s.engine.skin = ranged(top, "skin", 0.0, coordinate_limit, 1e-3, true);
  s.engine.threads = int(count(top, "threads", 1024, 1));
  if (top.has("bounds")) {
    const auto b = top.object("bounds");
    b.allow_only({"min", "max"});
    s.engine.bounds = std::pair{vector3(b, "min"), vector3(b, "max")};
  }

  const auto& walls = top.member("walls");
  if (!walls.is_null() && !walls.is_array())
    top.fail("walls", "an array");
  for (std::size_t k = 0; walls.is_array() && k < walls.size(); ++k) {
    const auto w = element(top, "walls", walls[k], k, src);
    body b;
    b.name = w.has("name") ? w.string("name") : "wall" + std::to_string(k);
    if (w.has("mesh")) {
      w.allow_only({"name", "mesh", "scale", "motion", "youngs_modulus", "poisson_ratio",
                    "restitution", "friction"});
      b.kind = body::shape::mesh;
      const double scale = ranged(w, "scale", 0.0, huge, 1.0, true);
      b.surface = std::make_shared<const dembreak::host::mesh_surface>(
          dembreak::host::stl::read(dir / w.string("mesh"), scale),
          (dir / w.string("mesh")).string());
    } else {
      w.allow_only({"name", "point", "normal", "velocity", "travel", "motion", "youngs_modulus",
                    "poisson_ratio", "restitution", "friction"});
      b.kind = body::shape::plane;
      b.wall.point = vector3(w, "point");
      b.wall.normal = vector3(w, "normal");
      if (!(b.wall.normal.norm() > 0.0))
        w.fail("normal", "a non-zero vector");
      b.wall.velocity = vector3(w, "velocity", vec3::Zero());
      b.wall.travel = ranged(w, "travel", 0.0, huge, huge);
      if (w.has("motion") && (w.has("velocity") || w.has("travel")))
        w.fail("motion", "absent when \"velocity\" makes the plane a piston");
    }
    if (w.has("motion"))
      b.motion = read_motion(w.object("motion"));
    read_contact_constants(w, b);
    s.bodies.push_back(b);
  }
  const auto& imps = top.member("impactors");
  if (!imps.is_null() && !imps.is_array())
    top.fail("impactors", "an array");
  for (std::size_t k = 0; imps.is_array() && k < imps.size(); ++k) {
    const auto w = element(top, "impactors", imps[k], k, src);
    w.allow_only({"name", "centre", "radius", "density", "velocity", "fixed", "youngs_modulus",
                  "poisson_ratio", "restitution", "friction"});
    body b = impactor(w, "impactor" + std::to_string(k));
    b.ball.centre = vector3(w, "centre");
    b.ball.velocity = vector3(w, "velocity", vec3::Zero());
    b.ball.fixed = flag(w, "fixed", false);
    s.bodies.push_back(b);
  }

  read_flow(top, src, s);
  const nlohmann::json none = nlohmann::json::array();
  const auto& sources = s.feed && !top.has("particles") ? none : top.member("particles");
  if (!sources.is_array() || (sources.empty() && !s.feed))
    top.fail("particles", "a non-empty array of particle sources (may be empty with a feed)");
  vec3 lo = vec3::Constant(huge), hi = vec3::Constant(-huge);
  bool have_box = false;
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const auto p = element(top, "particles", sources[k], k, src);
    const std::string type = p.string("type");
    if (type == "lattice") {
      p.allow_only({"type", "origin", "counts", "spacing", "radius", "radius_range", "align",
                    "jitter", "velocity", "material", "seed", "ball"});
      const vec3 origin = vector3(p, "origin");
      const auto n = p.array<double>("counts");
      const auto whole = [](double x) { return x >= 1.0 && x == std::floor(x); };
      if (n.size() != 3 || !whole(n[0]) || !whole(n[1]) || !whole(n[2]))
        p.fail("counts", "three whole numbers >= 1");
      if (const double total = double(s.particles.size()) + n[0] * n[1] * n[2];
          total > double(max_particles()))
        p.fail("counts", "at most " + std::to_string(max_particles()) +
                             " particles in all (this machine's memory at about " +
                             std::to_string(bytes_per_particle) + " bytes per particle), got " +
                             shown(total));
      const double spacing = ranged(p, "spacing", 0.0, coordinate_limit, {}, true);
      std::pair<double, double> radii;
      if (p.has("radius_range")) {
        const auto r = p.array<double>("radius_range");
        if (r.size() != 2 || !(r[0] > 0.0 && r[0] <= r[1] && r[1] <= coordinate_limit))
          p.fail("radius_range", "[min, max] with 0 < min <= max (m)");
        radii = {r[0], r[1]};
      } else {
        radii.first = radii.second = ranged(p, "radius", 0.0, coordinate_limit, {}, true);
      }
      const std::string align = p.has("align") ? p.string("align") : "centre";
      if (align != "centre" && align != "bottom")
        p.fail("align", "\"centre\" or \"bottom\" (got '" + align + "')");
      const double jitter = ranged(p, "jitter", 0.0, coordinate_limit, 0.0);
      const vec3 v = vector3(p, "velocity", vec3::Zero());
      const auto mat = std::uint32_t(count(p, "material", nm, 0));
      std::optional<body> ball;
      double ball_gap = 0.0, ball_energy = 0.0;
      if (p.has("ball")) {
        const auto w = p.object("ball");
        w.allow_only({"radius", "density", "gap", "specific_energy", "youngs_modulus",
                      "poisson_ratio", "restitution", "friction"});
        ball = impactor(w, "ball");
        ball_gap = ranged(w, "gap", 0.0, coordinate_limit, 5e-4);
        ball_energy = ranged(w, "specific_energy", 0.0, huge, {}, true);
        if (!(s.engine.gravity.norm() > 0.0))
          top.fail("gravity", "non-zero when a source has drop-weight balls");
      }
      std::uint64_t state = count(p, "seed", 1e15, 1) * 0x9E3779B97F4A7C15ull + 1;
      const auto uniform = [&] { // splitmix64 → [-1, 1)
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return double((z ^ (z >> 31)) >> 11) * 0x1.0p-52 - 1.0;
      };
      for (std::size_t z = 0; z < std::size_t(n[2]); ++z)
        for (std::size_t y = 0; y < std::size_t(n[1]); ++y)
          for (std::size_t x = 0; x < std::size_t(n[0]); ++x) {
            vec3 pos = origin + spacing * vec3(double(x), double(y), double(z));
            for (int a = 0; a < 3; ++a)
              pos[a] += jitter * uniform();
            const double r = radii.first + (radii.second - radii.first) * 0.5 * (uniform() + 1.0);
            if (align == "bottom")
              pos[2] += r;
            if (!(pos.cwiseAbs().maxCoeff() <= coordinate_limit))
              p.fail("counts", "a lattice within ±" + shown(coordinate_limit) +
                                   " m of the origin (origin + spacing × counts)");
            s.particles.push_back({.position = pos, .velocity = v, .radius = r, .material = mat});
            if (ball) {
              // Kinetic energy on arrival = specific_energy · m_p, counting the fall over the gap
              // (the ball's actual potential energy, SPEC §12 IV.3.2).
              const vec3 down = s.engine.gravity.normalized();
              const double m_p =
                  *s.materials[mat].density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
              const double k0 =
                  ball_energy * m_p - ball->ball.mass * s.engine.gravity.norm() * ball_gap;
              if (!(k0 > 0.0))
                p.fail("ball", "a gap the ball falls less than the drop height over");
              body b = *ball;
              b.name = "ball " + std::to_string(s.particles.size() - 1);
              b.ball.centre = pos - down * (r + ball_gap + b.ball.radius);
              b.ball.velocity = down * std::sqrt(2.0 * k0 / b.ball.mass);
              s.bodies.push_back(b);
            }
          }
    } else if (type == "list") {
      p.allow_only({"type", "particles"});
      const auto& list = p.member("particles");
      if (!list.is_array())
        p.fail("particles", "an array");
      for (std::size_t q = 0; q < list.size(); ++q) {
        const json_object e(list[q], src,
                            "particles[" + std::to_string(k) + "].particles[" + std::to_string(q) +
                                "]");
        e.allow_only({"position", "radius", "velocity", "angular_velocity", "material"});
        s.particles.push_back({.position = vector3(e, "position"),
                               .velocity = vector3(e, "velocity", vec3::Zero()),
                               .angular_velocity = vector3(e, "angular_velocity", vec3::Zero()),
                               .radius = ranged(e, "radius", 0.0, coordinate_limit, {}, true),
                               .material = std::uint32_t(count(e, "material", nm, 0))});
      }
    } else if (type == "lammps_data") {
      p.allow_only({"type", "file", "material"});
      const auto d = lammps_data::read(dir / p.string("file"), max_particles());
      const auto mat = p.has("material") ? std::optional(count(p, "material", nm)) : std::nullopt;
      for (const auto& a : d.atoms) {
        const auto m = mat ? *mat : std::size_t(a.type - 1);
        if (a.type < 1 || double(m) > nm)
          p.fail("file", "atom types 1.." + std::to_string(s.materials.size()) +
                             " (one per material), or give \"material\"");
        s.particles.push_back({.position = a.position,
                               .velocity = a.velocity,
                               .angular_velocity = a.angular_velocity,
                               .radius = 0.5 * a.diameter,
                               .density = a.density,
                               .material = std::uint32_t(m)});
      }
      lo = lo.cwiseMin(d.lo);
      hi = hi.cwiseMax(d.hi);
      have_box = true;
    } else {
      p.fail("type", "one of lattice, list, lammps_data (got '" + type + "')");
    }
  }
  if (!have_box)
    for (const auto& p : s.particles) {
      lo = lo.cwiseMin(p.position - vec3::Constant(p.radius));
      hi = hi.cwiseMax(p.position + vec3::Constant(p.radius));
    }
  if (!have_box && s.feed) { // the particles to come
    lo = lo.cwiseMin(s.feed->lo);
    hi = hi.cwiseMax(s.feed->hi);
  }
  s.box_lo = lo;
  s.box_hi = hi;

  if (top.has("cycles")) {
    if (top.has("run"))
      top.fail("run", "absent when \"cycles\" gives the run length");
    const auto c = top.object("cycles");
    c.allow_only({"count", "period"});
    s.cycles = count(c, "count", 1e9);
    s.cycle_period = ranged(c, "period", 0.0, huge, {}, true);
    s.duration = double(s.cycles) * s.cycle_period;
  } else {
    const auto run = top.object("run");
    run.allow_only({"steps", "time", "warmup"});
    s.warmup = count(run, "warmup", 1e15, 0);
    if (run.has("time"))
      s.duration = ranged(run, "time", 0.0, huge, {}, true);
    else
      s.steps = count(run, "steps", 1e15);
  }

  if (top.has("output")) {
    const auto o = top.object("output");
    o.allow_only({"every", "csv", "vtk", "lammps_data", "history", "checkpoint"});
    s.output.every = count(o, "every", 1e15, 0);
    s.output.history = count(o, "history", 1e15, 0);
    s.output.checkpoint = count(o, "checkpoint", 1e15, 0);
    s.output.csv = flag(o, "csv", true);
    s.output.vtk = flag(o, "vtk", true);
    s.output.lammps = flag(o, "lammps_data", false);
  }

  if (top.has("breakage")) {
    const auto b = top.object("breakage");
    s.breakage = flag(b, "enabled", true);
    const auto settings = dembreak::io::options_from_json(top.member("breakage"), src, "breakage",
                                                          {"enabled"}, {s.model, s.mass_balance});
    s.model = settings.model;
    s.mass_balance = settings.mass_balance;
  }
  return s;
}

/// The engine of a scenario (particles added, breakage switched on if asked).
[[nodiscard]] inline engine build(const scenario& s) {
  std::vector<material> mats;
  for (const auto& m : s.materials)
    mats.push_back({m.name, *m.density, {m.elastic->youngs_modulus, m.elastic->poisson_ratio}});
  engine e(mats, s.engine);
  if (s.breakage)
    e.enable_breakage(s.materials, s.model, s.mass_balance);
  for (const auto& b : s.bodies)
    e.add_body(b);
  for (const auto& p : s.particles)
    e.add_particle(p);
  return e;
}

} // namespace minidem::scenario
