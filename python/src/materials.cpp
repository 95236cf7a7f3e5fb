// dembreak.Material: the material aggregate (SPEC §1), read from a JSON file or a dict of the same
// schema (io/json.hpp), with the same parse_error / invalid_parameter messages.
#include <pybind11/stl.h>

#include <dembreak/io/json.hpp>
#include <dembreak/material.hpp>

#include <string>

#include "common.hpp"

namespace dembreak::python {

namespace {

material from_dict(const py::dict& d) {
  return io::material_from_json(to_json(d, ""), "<dict>");
}

py::dict fracture_energy_dict(const fracture_energy_params& p) {
  py::dict d;
  d["e_inf"] = p.e_inf;
  d["d0"] = p.d0;
  d["phi"] = p.phi;
  d["sigma_inf"] = p.sigma_inf;
  d["d_star"] = p.d_star ? py::object(py::float_(*p.d_star)) : py::object(py::none());
  d["theta"] = p.theta ? py::object(py::float_(*p.theta)) : py::object(py::none());
  d["truncation"] = p.truncation;
  return d;
}

py::dict appearance_dict(const appearance_params& p) {
  py::dict d;
  for (std::size_t k = 0; k < p.t_n.size(); ++k) {
    py::list pair;
    pair.append(p.t_n[k].z);
    pair.append(p.t_n[k].w);
    d[py::str("t{}").format(appearance_params::n[k])] = pair;
  }
  return d;
}

/// The material as a dict of the material-file schema (README "Material files").
py::dict to_dict(const material& m) {
  py::dict d;
  d["name"] = m.name;
  d["fracture_energy"] = fracture_energy_dict(m.fracture_energy);
  d["damage"] = py::dict(py::arg("gamma") = m.damage.gamma);
  d["t10"] = py::dict(py::arg("A") = m.t10.A, py::arg("b_prime") = m.t10.b_prime);
  d["appearance"] = appearance_dict(m.appearance);
  if (m.elastic)
    d["elastic"] = py::dict(py::arg("youngs_modulus") = m.elastic->youngs_modulus,
                            py::arg("poisson_ratio") = m.elastic->poisson_ratio);
  if (m.density)
    d["density"] = *m.density;
  return d;
}

} // namespace

void bind_materials(py::module_& m) {
  py::class_<material>(m, "Material", R"doc(
A breakable material (SPEC §1): fracture energy, damage, t10 and appearance parameters, and the
optional elastic constants and density.

``Material(d)`` takes a dict of the material-file schema (the same keys, defaults and errors as a
JSON file); ``Material.from_file(path)`` reads a file. Every function taking a material also takes
such a dict. Bad values raise ``InvalidParameter`` naming the parameter, its value and the valid
range; unknown or missing keys raise ``ParseError``.)doc")
      .def(py::init(&from_dict), py::arg("d"), "A material from a dict of the file schema.")
      .def_static(
          "from_file",
          [](const py::object& path) {
            const auto os = py::module_::import("os");
            return io::read_material(py::str(os.attr("fspath")(path)).cast<std::string>());
          },
          py::arg("path"), "Reads and validates a material JSON file.")
      .def_static(
          "from_json",
          [](const std::string& text) {
            nlohmann::json j;
            try {
              j = nlohmann::json::parse(text);
            } catch (const nlohmann::json::parse_error& e) {
              throw parse_error(py::str("<string>: not valid JSON: {}").format(e.what()));
            }
            return io::material_from_json(j, "<string>");
          },
          py::arg("text"), "A material from a JSON string.")
      .def("to_dict", &to_dict, "The material as a dict of the material-file schema.")
      .def_property_readonly("name", [](const material& x) { return x.name; })
      .def_property_readonly(
          "fracture_energy",
          [](const material& x) { return fracture_energy_dict(x.fracture_energy); },
          "e_inf (J/kg), d0 (m), phi, sigma_inf, d_star (m), theta, truncation (SPEC §2).")
      .def_property_readonly(
          "gamma", [](const material& x) { return x.damage.gamma; }, "Damage exponent (III.5).")
      .def_property_readonly(
          "A", [](const material& x) { return x.t10.A; }, "Maximum t10 (%), III.6.")
      .def_property_readonly(
          "b_prime", [](const material& x) { return x.t10.b_prime; }, "t10 coefficient b', III.6.")
      .def_property_readonly(
          "appearance", [](const material& x) { return appearance_dict(x.appearance); },
          "(Z_n, W_n) of t2, t4, t25, t50, t75 (Table IV.4).")
      .def_property_readonly(
          "density", [](const material& x) { return x.density; }, "kg/m³, or None.")
      .def_property_readonly(
          "stiffness",
          [](const material& x) -> std::optional<double> {
            return x.elastic ? std::optional<double>(x.elastic->stiffness()) : std::nullopt;
          },
          "Y/(1 − ν²) (Pa) of III.4, or None without elastic constants.")
      .def("__repr__", [](const material& x) {
        return py::str("Material({!r}, e_inf={}, d0={}, phi={}, sigma_inf={})")
            .format(x.name, x.fracture_energy.e_inf, x.fracture_energy.d0, x.fracture_energy.phi,
                    x.fracture_energy.sigma_inf);
      });
  py::implicitly_convertible<py::dict, material>();
}

} // namespace dembreak::python
