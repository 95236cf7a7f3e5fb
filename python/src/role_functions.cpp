// Damage (SPEC §4, III.5), the energy split (§3, III.1–III.4), t10 (§5, III.6–III.7) and the
// appearance function (§6, II.5), vectorised over numpy arrays (broadcasting; the loops are C++).
#include <pybind11/numpy.h>

#include <dembreak/appearance.hpp>
#include <dembreak/damage.hpp>
#include <dembreak/energy_split.hpp>
#include <dembreak/material.hpp>
#include <dembreak/t10.hpp>

#include <optional>
#include <string>

#include "common.hpp"

namespace dembreak::python {

namespace {

double damage_of(double x, double gamma) {
  require(std::isfinite(x) && x > 0.0 && x < 1.0, "x", x, "in (0, 1) (x >= 1 means breakage)");
  return damage::tavares({.gamma = gamma}).solve(x);
}

/// The passing curve of the last t10 seen: a vectorised call over many x at one t10 builds it once.
class passing_cache {
public:
  explicit passing_cache(const material& m) : appearance_(m.appearance) {}
  double operator()(double t10, double x) {
    if (!curve_ || t10 != t10_) {
      curve_.emplace(appearance_.passing(t10));
      t10_ = t10;
    }
    return (*curve_)(x);
  }

private:
  appearance::incomplete_beta appearance_;
  std::optional<appearance::passing_curve> curve_;
  double t10_ = 0.0;
};

} // namespace

void bind_role_functions(py::module_& m) {
  m.def("damage", py::vectorize(&damage_of), py::arg("x"), py::arg("gamma"),
        "Damage D, the smallest root of D = [(2γ/(2γ − 5D + 5))·x]^(2γ/5) (III.5), for "
        "x = E_ef/(Ef·m_p) in (0, 1); the fracture energy becomes Ef·(1 − D) (II.7).");
  m.def("damaged_fracture_energy", py::vectorize([](double e_f, double e_spec, double gamma) {
          require(std::isfinite(e_f) && e_f > 0.0, "e_f", e_f, "finite and > 0 (J/kg)");
          require(std::isfinite(e_spec) && e_spec >= 0.0 && e_spec < e_f, "e_spec", e_spec,
                  "in [0, e_f) (e_spec >= e_f means breakage)");
          return e_spec == 0.0 ? e_f : e_f * (1.0 - damage_of(e_spec / e_f, gamma));
        }),
        py::arg("e_f"), py::arg("e_spec"), py::arg("gamma"),
        "Ef·(1 − D(E_spec/Ef)) (J/kg): a particle's fracture energy after an impact of specific "
        "effective energy E_spec < Ef that does not break it (II.7, III.5).");

  m.def("stiffness", py::vectorize([](double youngs_modulus, double poisson_ratio) {
          const elastic_params e{youngs_modulus, poisson_ratio};
          e.validate();
          return e.stiffness();
        }),
        py::arg("youngs_modulus"), py::arg("poisson_ratio"), "k = Y/(1 − ν²) (Pa), eq. III.4.");
  m.def(
      "split_factor",
      py::vectorize([](double k_p, double k_surf, bool same_material, double k_steel) {
        require(detail::positive(k_p), "k_p", k_p, "finite and > 0 (Pa)");
        require(detail::positive(k_surf), "k_surf", k_surf, "finite and > 0 (Pa)");
        return energy_split::thesis({.k_steel = k_steel}).factor(k_p, {k_surf, same_material});
      }),
      py::arg("k_p"), py::arg("k_surf"), py::arg("same_material") = false,
      py::arg("k_steel") = 236e9,
      "Factor e of E_ef = e·(c_n E_norm + c_t E_tang): ½ between particles of the same material "
      "(III.1), else (k_surf/(k_surf + k_p))·((k_steel + k_p)/k_steel) (III.3); 1 against steel.");
  m.def("effective_energy",
        py::vectorize([](double e_norm, double e_tang, double factor, double c_n, double c_t,
                         double e_min) {
          const energy_split::weighted w({.c_n = c_n, .c_t = c_t, .e_min = e_min});
          require(std::isfinite(e_norm) && e_norm >= 0.0, "e_norm", e_norm, "finite and >= 0 (J)");
          require(std::isfinite(e_tang) && e_tang >= 0.0, "e_tang", e_tang, "finite and >= 0 (J)");
          return w.ignored(e_norm, e_tang) ? 0.0 : w.e_ef(factor, e_norm, e_tang);
        }),
        py::arg("e_norm"), py::arg("e_tang"), py::arg("factor") = 1.0, py::arg("c_n") = 1.0,
        py::arg("c_t") = 1.0, py::arg("e_min") = 0.0,
        "E_ef = factor·(c_n E_norm + c_t E_tang) (J), 0 when E_norm + E_tang < E_min (SPEC §3).");

  m.def("t10", py::vectorize([](const material* x, double e_spec, double d) {
          require(std::isfinite(e_spec) && e_spec > 0.0, "e_spec", e_spec, "finite and > 0 (J/kg)");
          return t10::tavares(x->t10).t10(e_spec,
                                          fracture_energy::lognormal(x->fracture_energy).at(d));
        }),
        py::arg("material").none(false), py::arg("e_spec"), py::arg("size"),
        "t10 = A·[1 − exp(−b'·E_spec/E50b)] (%), III.6, with E50b of III.7 (stable form).");
  m.def("e50b", py::vectorize([](const material* x, double e_spec, double d) {
          require(std::isfinite(e_spec) && e_spec > 0.0, "e_spec", e_spec, "finite and > 0 (J/kg)");
          return t10::e50b(e_spec, fracture_energy::lognormal(x->fracture_energy).at(d));
        }),
        py::arg("material").none(false), py::arg("e_spec"), py::arg("size"),
        "E50b (J/kg), III.7: the median fracture energy of the particles of size d that E_spec "
        "breaks.");

  m.def(
      "t_n",
      [](const material& x,
         const py::array_t<double, py::array::c_style | py::array::forcecast>& t10) {
        const appearance::incomplete_beta app(x.appearance);
        std::vector<py::ssize_t> shape(t10.shape(), t10.shape() + t10.ndim());
        shape.push_back(5);
        py::array_t<double> out(shape);
        const double* in = t10.data();
        double* o = out.mutable_data();
        for (py::ssize_t k = 0; k < t10.size(); ++k) {
          const auto t = app.t_n(in[k]);
          for (std::size_t j = 0; j < 5; ++j)
            o[5 * k + py::ssize_t(j)] = t.t_n[j];
        }
        return out;
      },
      py::arg("material").none(false), py::arg("t10"),
      "t_n = 100·I_{t10/100}(Z_n, W_n) (%) for n = 2, 4, 25, 50, 75 (II.5, Table IV.4): an array "
      "of shape t10.shape + (5,).");
  m.def(
      "passing",
      [](const material& x, const py::object& t10, const py::object& relative_size) {
        passing_cache cache(x);
        return py::vectorize([&cache](double t, double s) { return cache(t, s); })(
            t10.cast<py::array_t<double>>(), relative_size.cast<py::array_t<double>>());
      },
      py::arg("material").none(false), py::arg("t10"), py::arg("relative_size"),
      "Cumulative mass percent P(x) passing x·(parent size) for a breakage of intensity t10 (%): "
      "PCHIP in (ln x, ln P) through (1, 100), (1/n, t_n), power law below 1/75 (SPEC §6).");
}

} // namespace dembreak::python
