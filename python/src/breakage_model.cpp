// dembreak.BreakageModel: breakage_model over a particle store held in C++ for a Python host
// (SPEC §3–11). The Python API takes contact events in batches of arrays and returns the removals
// and fragments (with their parents) as arrays; it does not expose the C++ call sequence.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <dembreak/breakage_model.hpp>
#include <dembreak/concepts.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common.hpp"

namespace dembreak::python {

namespace {

struct host_particle {
  Eigen::Vector3d position;
  Eigen::Vector3d velocity;
  Eigen::Vector3d angular_velocity;
  double diameter;
  double mass;
  std::size_t material;
  particle_state state;
  bool alive;
  std::int64_t parent; // id of the parent for fragments, −1 otherwise
};

/// Particles by index; a removed particle is only flagged, so ids stay valid.
struct host_store {
  std::vector<host_particle> particles;
};

} // namespace
} // namespace dembreak::python

template <> struct dembreak::particle_store_traits<dembreak::python::host_store> {
  using store = dembreak::python::host_store;
  using id_type = std::size_t;
  static double diameter(const store& s, id_type i) { return s.particles[i].diameter; }
  static double mass(const store& s, id_type i) { return s.particles[i].mass; }
  static Eigen::Vector3d position(const store& s, id_type i) { return s.particles[i].position; }
  static Eigen::Vector3d velocity(const store& s, id_type i) { return s.particles[i].velocity; }
  static Eigen::Vector3d angular_velocity(const store& s, id_type i) {
    return s.particles[i].angular_velocity;
  }
  static std::size_t material(const store& s, id_type i) { return s.particles[i].material; }
  static particle_state& state(store& s, id_type i) { return s.particles[i].state; }
  static void remove(store& s, id_type i) { s.particles[i].alive = false; }
  static id_type insert(store& s, const planned_fragment<id_type>& f) {
    s.particles.push_back({f.position, f.velocity, f.angular_velocity, f.diameter, f.mass,
                           f.material, f.state, true, static_cast<std::int64_t>(f.parent)});
    return s.particles.size() - 1;
  }
};

namespace dembreak::python {

namespace {

using model_type = breakage_model<host_store, selectable_config>;
using body = contact_body<std::size_t>;
using array_d = py::array_t<double, py::array::c_style | py::array::forcecast>;
using array_i = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

std::vector<material> materials_from(const py::iterable& list) {
  std::vector<material> out;
  for (const auto& item : list)
    out.push_back(item.cast<material>());
  return out;
}

/// Element k of an array of size n, or the single element of an array of size 1.
template <class T>
T at(const py::array_t<T, py::array::c_style | py::array::forcecast>& a, py::ssize_t k) {
  return a.size() == 1 ? a.data()[0] : a.data()[k];
}

/// An array of one value, broadcast by at().
template <class T> py::array_t<T, py::array::c_style | py::array::forcecast> single(T value) {
  py::array_t<T, py::array::c_style | py::array::forcecast> a(1);
  a.mutable_data()[0] = value;
  return a;
}

void check_length(const char* name, py::ssize_t size, py::ssize_t n) {
  if (size != n && size != 1)
    throw invalid_parameter(std::string(name) + " has " + std::to_string(size) +
                            " values: must have " + std::to_string(n) + " (or 1)");
}

/// Rows of an (n, 3) array (or one row for all), zero when `value` is None.
std::vector<Eigen::Vector3d> vectors(const char* name, const py::object& value, py::ssize_t n,
                                     const Eigen::Vector3d& fallback) {
  std::vector<Eigen::Vector3d> out(std::size_t(n), fallback);
  if (value.is_none())
    return out;
  const auto a = value.cast<array_d>();
  const bool one = a.ndim() == 1 && a.shape(0) == 3;
  if (!one && !(a.ndim() == 2 && a.shape(1) == 3 && a.shape(0) == n))
    throw invalid_parameter(std::string(name) + " must have shape (" + std::to_string(n) +
                            ", 3) or (3,)");
  for (py::ssize_t k = 0; k < n; ++k) {
    const double* r = a.data() + (one ? 0 : 3 * k);
    out[std::size_t(k)] = {r[0], r[1], r[2]};
  }
  return out;
}

py::array_t<double> rows(const std::vector<Eigen::Vector3d>& v) {
  py::array_t<double> out({static_cast<py::ssize_t>(v.size()), py::ssize_t(3)});
  for (std::size_t k = 0; k < v.size(); ++k)
    for (int j = 0; j < 3; ++j)
      out.mutable_data()[3 * k + std::size_t(j)] = v[k][j];
  return out;
}

template <class T> py::array_t<T> array_of(const std::vector<T>& v) {
  return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
}

class host_model {
public:
  host_model(const py::iterable& materials, const py::object& options)
      : materials_(static_cast<std::int64_t>(py::len(materials))),
        model_(make(materials_from(materials), options)) {}

  py::array_t<std::int64_t> add_particles(const array_d& diameter, const array_d& mass,
                                          const py::object& position, const py::object& velocity,
                                          const py::object& omega, const py::object& material,
                                          const py::object& uid) {
    const py::ssize_t n = diameter.size();
    check_length("mass", mass.size(), n);
    const auto p = vectors("position", position, n, Eigen::Vector3d::Zero());
    const auto v = vectors("velocity", velocity, n, Eigen::Vector3d::Zero());
    const auto w = vectors("omega", omega, n, Eigen::Vector3d::Zero());
    const auto mat = material.is_none() ? single<std::int64_t>(0) : material.cast<array_i>();
    check_length("material", mat.size(), n);
    using uid_array = py::array_t<std::uint64_t, py::array::c_style | py::array::forcecast>;
    const auto uids = uid.is_none() ? uid_array(0) : uid.cast<uid_array>();
    if (!uid.is_none())
      check_length("uid", uids.size(), n);
    const auto materials = materials_;
    for (py::ssize_t k = 0; k < n; ++k) { // validate all before adding any
      const std::string i = "[" + std::to_string(k) + "]";
      require(detail::positive(at(diameter, k)), "diameter" + i, at(diameter, k),
              "finite and > 0 (m)");
      require(detail::positive(at(mass, k)), "mass" + i, at(mass, k), "finite and > 0 (kg)");
      const auto m = at(mat, k);
      require(m >= 0 && m < materials, "material" + i, double(m),
              "an index in [0, " + std::to_string(materials) + ")");
      if (!uid.is_none())
        require(uids.data()[k] != 0, "uid" + i, 0.0, "non-zero (0 means none)");
    }
    py::array_t<std::int64_t> ids(n);
    for (py::ssize_t k = 0; k < n; ++k) {
      const std::size_t id = store_.particles.size();
      store_.particles.push_back({p[std::size_t(k)], v[std::size_t(k)], w[std::size_t(k)],
                                  at(diameter, k), at(mass, k), std::size_t(at(mat, k)),
                                  particle_state{}, true, -1});
      model_.on_particle_created(store_, id, uid.is_none() ? next_uid_++ : uids.data()[k]);
      ids.mutable_data()[k] = static_cast<std::int64_t>(id);
    }
    return ids;
  }

  void contact_begin(const array_i& first, const array_i& second, const py::object& stiffness) {
    for_each_event(first, second, stiffness, [&](py::ssize_t, contact_event<std::size_t>& e) {
      model_.on_contact_begin(store_, e);
    });
  }

  void contact_end(const array_i& first, const array_i& second, const array_d& e_norm,
                   const array_d& e_tang, const py::object& normal, const py::object& stiffness) {
    const py::ssize_t n = first.size();
    check_length("e_norm", e_norm.size(), n);
    check_length("e_tang", e_tang.size(), n);
    const auto normals = vectors("normal", normal, n, Eigen::Vector3d::UnitZ());
    for (py::ssize_t k = 0; k < n; ++k) { // validate all before applying any
      const std::string i = "[" + std::to_string(k) + "]";
      require(std::isfinite(at(e_norm, k)) && at(e_norm, k) >= 0.0, "e_norm" + i, at(e_norm, k),
              "finite and >= 0 (J)");
      require(std::isfinite(at(e_tang, k)) && at(e_tang, k) >= 0.0, "e_tang" + i, at(e_tang, k),
              "finite and >= 0 (J)");
    }
    for_each_event(first, second, stiffness, [&](py::ssize_t k, contact_event<std::size_t>& e) {
      e.e_norm = at(e_norm, k);
      e.e_tang = at(e_tang, k);
      e.normal = normals[std::size_t(k)];
      model_.on_contact_end(store_, e);
    });
  }

  /// This step's compression work per particle (SPEC §10): one call per step for the particles
  /// the host loads (the model ignores those with fewer than 2 contacts), with the kinetic
  /// energy its free loaders still bring (compression::approach; none: 0) and its signed work
  /// (compression::net_work, stroke_end unloading; none: the work).
  void compression(const array_i& ids, const array_d& work, const py::object& approach,
                   const py::object& net) {
    const py::ssize_t n = ids.size();
    check_length("work", work.size(), n);
    const array_d signed_work = net.is_none() ? work : net.cast<array_d>();
    check_length("net", signed_work.size(), n);
    array_d k_j = approach.is_none() ? array_d(n) : approach.cast<array_d>();
    if (approach.is_none())
      std::fill(k_j.mutable_data(), k_j.mutable_data() + n, 0.0);
    check_length("approach", k_j.size(), n);
    for (py::ssize_t k = 0; k < n; ++k) { // validate all before applying any
      id("ids", ids, k);
      require(std::isfinite(at(work, k)), "work[" + std::to_string(k) + "]", at(work, k),
              "finite (J)");
      require(std::isfinite(at(k_j, k)) && at(k_j, k) >= 0.0, "approach[" + std::to_string(k) + "]",
              at(k_j, k), "finite and >= 0 (J)");
      require(std::isfinite(at(signed_work, k)), "net[" + std::to_string(k) + "]",
              at(signed_work, k), "finite (J)");
    }
    for (py::ssize_t k = 0; k < n; ++k)
      model_.on_compression(store_, id("ids", ids, k), at(work, k), at(k_j, k), at(signed_work, k));
  }

  /// δ_i/δ of each contact for its first body's compression work (0 for a sibling release).
  py::array_t<double> compression_share(const array_i& first, const array_i& second,
                                        const py::object& stiffness) {
    std::vector<double> out;
    for_each_event(first, second, stiffness, [&](py::ssize_t, contact_event<std::size_t>& e) {
      out.push_back(model_.compression_share(store_, e.first.id, e.second));
    });
    return array_of(out);
  }

  /// `close(ids)`, when given, ends the host's open contacts of particles `ids` and returns them
  /// as a dict of arrays first, second (-1: geometry), e_norm, e_tang, and optionally normal,
  /// overlap, stiffness (the model's cascade, SPEC §3, §9).
  py::dict apply(const py::object& close) {
    const std::size_t before = store_.particles.size();
    struct python_closer {
      host_model& host;
      const py::object& callback;
      bool close_ids(std::span<const std::size_t> ids, contact_sink<std::size_t> sink) {
        if (ids.empty())
          return false;
        std::vector<std::int64_t> v(ids.begin(), ids.end());
        const py::dict ended = callback(array_of(v));
        const auto get = [&](const char* key) {
          return ended.contains(key) ? py::object(ended[key]) : py::object(py::none());
        };
        const auto first = get("first").cast<array_i>(), second = get("second").cast<array_i>();
        const auto e_norm = get("e_norm").cast<array_d>(), e_tang = get("e_tang").cast<array_d>();
        const py::ssize_t n = first.size();
        check_length("close(...)['e_norm']", e_norm.size(), n);
        check_length("close(...)['e_tang']", e_tang.size(), n);
        const auto normals =
            vectors("close(...)['normal']", get("normal"), n, Eigen::Vector3d::UnitZ());
        const auto overlap =
            get("overlap").is_none() ? single(0.0) : get("overlap").cast<array_d>();
        check_length("close(...)['overlap']", overlap.size(), n);
        host.for_each_event(first, second, get("stiffness"),
                            [&](py::ssize_t k, contact_event<std::size_t>& e) {
                              e.e_norm = at(e_norm, k);
                              e.e_tang = at(e_tang, k);
                              e.normal = normals[std::size_t(k)];
                              e.overlap = at(overlap, k);
                              sink(e);
                            });
        return true;
      }
      bool close(std::span<const std::size_t> ids, contact_sink<std::size_t> sink) {
        return close_ids(ids, sink);
      }
    };
    breakage_plan<std::size_t> plan;
    if (close.is_none()) {
      plan = model_.break_pending(store_);
    } else {
      python_closer c{*this, close};
      plan = model_.break_pending(store_, c);
    }
    apply_plan(store_, plan);
    std::vector<std::int64_t> removed(plan.removals.begin(), plan.removals.end());
    const auto log = model_.take_log();
    py::dict fragments = columns(before, store_.particles.size());
    std::vector<std::uint64_t> parent_uid;
    for (std::size_t k = before; k < store_.particles.size(); ++k)
      parent_uid.push_back(store_.particles[std::size_t(store_.particles[k].parent)].state.uid);
    fragments["parent_uid"] = array_of(parent_uid);

    const std::size_t b = log.breakages.size();
    std::vector<double> e_ef(b), t10(b), table_t10(b), mass_error(b), absorbed(b), capacity(b);
    std::vector<std::uint64_t> broken_uid(b);
    std::vector<std::int64_t> count(b), family(b);
    std::vector<std::uint8_t> compression(b);
    for (std::size_t k = 0; k < b; ++k) {
      const auto& r = log.breakages[k];
      broken_uid[k] = r.uid;
      e_ef[k] = r.e_ef;
      t10[k] = r.t10;
      table_t10[k] = r.table_t10;
      family[k] = static_cast<std::int64_t>(r.family);
      count[k] = static_cast<std::int64_t>(r.fragments);
      mass_error[k] = r.mass_error;
      absorbed[k] = r.absorbed;
      capacity[k] = r.capacity;
      compression[k] = r.rule == breakage_rule::compression ? 1 : 0;
    }
    py::dict breakages;
    breakages["uid"] = array_of(broken_uid);
    breakages["e_ef"] = array_of(e_ef);
    breakages["t10"] = array_of(t10);
    breakages["table_t10"] = array_of(table_t10);
    breakages["family"] = array_of(family);
    breakages["fragments"] = array_of(count);
    breakages["mass_error"] = array_of(mass_error);
    breakages["e_absorbed"] = array_of(absorbed);
    breakages["capacity"] = array_of(capacity);
    breakages["compression"] = array_of(compression).attr("astype")("bool");
    damages_ += log.damages.size();

    py::dict out;
    out["removed"] = array_of(removed);
    out["fragments"] = fragments;
    out["breakages"] = breakages;
    return out;
  }

  py::dict particles() const {
    py::dict d = columns(0, store_.particles.size());
    std::vector<double> compression_energy;
    std::vector<std::uint8_t> alive, pending;
    for (const auto& p : store_.particles) {
      compression_energy.push_back(p.state.compression_energy);
      alive.push_back(p.alive ? 1 : 0);
      pending.push_back(p.state.pending ? 1 : 0);
    }
    d["compression_energy"] = array_of(compression_energy);
    d["alive"] = array_of(alive).attr("astype")("bool");
    d["pending"] = array_of(pending).attr("astype")("bool");
    return d;
  }

  py::dict ledger() const {
    const auto t = model_.ledger().totals();
    py::dict d;
    d["parent"] = t.parent;
    d["fragments"] = t.fragments;
    d["banked"] = t.banked;
    d["lost"] = t.lost;
    d["events"] = model_.ledger().events();
    d["damages"] = damages_;
    return d;
  }

  py::dict fines(std::size_t material) const {
    const auto& bank = model_.fines();
    require(material < bank.materials(), "material", double(material),
            "an index in [0, " + std::to_string(bank.materials()) + ")");
    const auto mass = bank.mass(material);
    std::vector<double> edge(mass.size());
    for (std::size_t k = 0; k < mass.size(); ++k)
      edge[k] = bank.upper_edge(k);
    py::dict d;
    d["upper_edge"] = array_of(edge);
    d["mass"] = array_of(std::vector<double>(mass.begin(), mass.end()));
    return d;
  }

  py::array_t<double> sibling_force_scale(const array_i& i, const array_i& j) {
    const py::ssize_t n = i.size();
    check_length("j", j.size(), n);
    py::array_t<double> out(n);
    for (py::ssize_t k = 0; k < n; ++k)
      out.mutable_data()[k] = model_.sibling_force_scale(store_, id("i", i, k), id("j", j, k));
    return out;
  }

  [[nodiscard]] std::size_t pending() const { return model_.pending(); }
  [[nodiscard]] std::size_t size() const { return store_.particles.size(); }
  [[nodiscard]] double k_steel() const { return model_.options().energy_split.k_steel; }
  [[nodiscard]] py::list family_table(std::size_t m) const {
    py::list sets;
    for (const auto& s : model_.table(m).sets())
      sets.append(py::dict(py::arg("t10") = s.t10(), py::arg("families") = s.size()));
    return sets;
  }

private:
  /// The columns every particle has, for particles [first, last): id, parent (−1 for none),
  /// uid, position, velocity, omega, diameter, mass, material, fracture_energy.
  py::dict columns(std::size_t first, std::size_t last) const {
    const std::size_t n = last - first;
    std::vector<std::int64_t> id(n), parent(n), material(n);
    std::vector<std::uint64_t> uid(n);
    std::vector<double> diameter(n), mass(n), fracture_energy(n);
    std::vector<Eigen::Vector3d> position(n), velocity(n), omega(n);
    for (std::size_t k = 0; k < n; ++k) {
      const auto& p = store_.particles[first + k];
      id[k] = static_cast<std::int64_t>(first + k);
      parent[k] = p.parent;
      material[k] = static_cast<std::int64_t>(p.material);
      uid[k] = p.state.uid;
      diameter[k] = p.diameter;
      mass[k] = p.mass;
      fracture_energy[k] = p.state.fracture_energy;
      position[k] = p.position;
      velocity[k] = p.velocity;
      omega[k] = p.angular_velocity;
    }
    py::dict d;
    d["id"] = array_of(id);
    d["parent"] = array_of(parent);
    d["uid"] = array_of(uid);
    d["position"] = rows(position);
    d["velocity"] = rows(velocity);
    d["omega"] = rows(omega);
    d["diameter"] = array_of(diameter);
    d["mass"] = array_of(mass);
    d["material"] = array_of(material);
    d["fracture_energy"] = array_of(fracture_energy);
    return d;
  }

  /// The model of a dict of options by name; log_events is not one (apply() reads the log).
  static model_type make(std::vector<material> materials, const py::object& options) {
    static const auto names = option_names_except({"log_events"});
    const auto settings = settings_from(options, names);
    return model_type(std::move(materials), settings.model, settings.mass_balance);
  }

  std::size_t id(const char* name, const array_i& a, py::ssize_t k) const {
    const auto v = a.data()[k];
    const auto n = static_cast<std::int64_t>(store_.particles.size());
    if (v < 0 || v >= n || !store_.particles[std::size_t(v)].alive)
      throw invalid_parameter(std::string(name) + "[" + std::to_string(k) +
                              "] = " + std::to_string(v) + " is invalid: must be the id of a " +
                              "live particle, in [0, " + std::to_string(n) + ")");
    return std::size_t(v);
  }

  /// Builds the event of each (first[k], second[k]); second[k] = −1 is geometry of stiffness
  /// stiffness[k] (Pa; default: the model's k_steel). All ids are checked before any event runs.
  template <class F>
  void for_each_event(const array_i& first, const array_i& second, const py::object& stiffness,
                      F&& f) {
    const py::ssize_t n = first.size();
    check_length("second", second.size(), n);
    const auto k_geo = stiffness.is_none() ? single(k_steel()) : stiffness.cast<array_d>();
    check_length("stiffness", k_geo.size(), n);
    std::vector<contact_event<std::size_t>> events(static_cast<std::size_t>(n));
    for (py::ssize_t k = 0; k < n; ++k) {
      auto& e = events[std::size_t(k)];
      e.first = body::particle(id("first", first, k));
      if (at(second, k) == -1) {
        require(detail::positive(at(k_geo, k)), "stiffness[" + std::to_string(k) + "]",
                at(k_geo, k), "finite and > 0 (Pa)");
        e.second = body::geometry(at(k_geo, k));
      } else {
        e.second = body::particle(id("second", second, k));
      }
    }
    for (py::ssize_t k = 0; k < n; ++k)
      f(k, events[std::size_t(k)]);
  }

  host_store store_;
  std::int64_t materials_; // number of materials
  model_type model_;
  std::uint64_t next_uid_ = 1;
  std::size_t damages_ = 0;
};

} // namespace

void bind_breakage_model(py::module_& m) {
  py::class_<host_model>(m, "BreakageModel", R"doc(
The breakage model over a particle store kept in C++ (SPEC §3–11), for a Python host: a DEM
written in Python, LAMMPS's or Chrono's Python interface.

``BreakageModel(materials, options=None)``: materials a list of Material (or dicts; each needs
``elastic``); options a dict {name: value} of the options by name of scenario files, LAMMPS's
``fix dembreak`` and dembreak-calc (io/options.hpp; e.g. seed, mass_balance, family_rule,
bank_top_size, sibling_coefficient, compression_trigger), all but log_events, with the same
valid values and messages. The energy split is the thesis policy.

A host adds particles (each gets its Ef from the stream (seed, uid, 0)), reports contact events
in batches of arrays (an id of -1 as the second body is geometry of the given stiffness, by
default steel), then calls ``apply()`` after its force loop and applies what it returns: the ids
removed and the fragments to insert, with their parents.)doc")
      .def(py::init<const py::iterable&, const py::object&>(), py::arg("materials"),
           py::arg("options") = py::none())
      .def("add_particles", &host_model::add_particles, py::arg("diameter"), py::arg("mass"),
           py::arg("position") = py::none(), py::arg("velocity") = py::none(),
           py::arg("omega") = py::none(), py::arg("material") = py::none(),
           py::arg("uid") = py::none(),
           "Adds particles (diameter m, mass kg, (n, 3) position, velocity, omega, material "
           "index, optional non-zero uids; default uids 1, 2, ...) and returns their ids.")
      .def("contact_begin", &host_model::contact_begin, py::arg("first"), py::arg("second"),
           py::arg("stiffness") = py::none(),
           "Contacts that start (counts contacts for compression and siblings, SPEC §9–10).")
      .def("contact_end", &host_model::contact_end, py::arg("first"), py::arg("second"),
           py::arg("e_norm"), py::arg("e_tang"), py::arg("normal") = py::none(),
           py::arg("stiffness") = py::none(),
           "Contacts that end with dissipated energies e_norm, e_tang (J): energy split, breakage "
           "test, damage (SPEC §3–4). second = -1: geometry of stiffness[k] (Pa, default steel).")
      .def("compression", &host_model::compression, py::arg("ids"), py::arg("work"),
           py::arg("approach") = py::none(), py::arg("net") = py::none(),
           "This step's compression work (J) of particles `ids`, once per step: the sum over "
           "each particle's contacts of F_n * max(0, share * overlap change) (SPEC §10); "
           "approach: the kinetic energy (J) their free loaders still bring (default 0; "
           "docs/stressing_events.md); net: the sum of F_n * share * overlap change, signed "
           "(default: work), by which stroke_end unloading ends a stroke.")
      .def("compression_share", &host_model::compression_share, py::arg("first"), py::arg("second"),
           py::arg("stiffness") = py::none(),
           "The share of each contact's overlap change in its first body's compression work.")
      .def("apply", &host_model::apply, py::arg("close") = py::none(),
           "Breaks the queued particles; close(ids), when given, ends the host's open contacts "
           "of ids and returns them as dict(first, second, e_norm, e_tang[, normal, overlap, "
           "stiffness]). Returns dict(removed=ids, fragments=dict(id, parent, parent_uid, "
           "uid, position, velocity, omega, diameter, mass, material, fracture_energy), "
           "breakages=dict(uid, e_ef, t10, table_t10, family, fragments, mass_error, "
           "compression)). Fragment ids are the host ids the model gives them.")
      .def("particles", &host_model::particles, "Every particle (removed ones too) as arrays.")
      .def(
          "ledger", &host_model::ledger,
          "Mass ledger totals (kg): parent = fragments + banked + lost (SPEC §8); events, damages.")
      .def("fines", &host_model::fines, py::arg("material") = 0,
           "The fines bank of a material: upper_edge (m) and mass (kg) per size class.")
      .def("sibling_force_scale", &host_model::sibling_force_scale, py::arg("i"), py::arg("j"),
           "The factor of the normal repulsion between particles i and j (SPEC §9).")
      .def("family_table", &host_model::family_table, py::arg("material") = 0,
           "The t10 grid of a material's family table and the families per value.")
      .def_property_readonly("pending", &host_model::pending, "Particles queued for breakage.")
      .def("__len__", &host_model::size);
}

} // namespace dembreak::python
