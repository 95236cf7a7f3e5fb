// Fragment families, family sets and family tables (SPEC §7), returned as dicts of numpy arrays.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <dembreak/appearance.hpp>
#include <dembreak/families.hpp>
#include <dembreak/io/options.hpp>
#include <dembreak/material.hpp>
#include <dembreak/random.hpp>

#include "common.hpp"

namespace dembreak::python {

namespace {

py::array_t<double> array_of(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

/// A family set as a dict: its t10, classes (relative sizes D_i, retained w_i, fines), the counts
/// (families × classes), each family's mass loss and probability of being drawn.
py::dict set_dict(const families::family_set& s) {
  const auto& c = s.size_classes();
  const auto n = static_cast<py::ssize_t>(c.size.size());
  const auto f = static_cast<py::ssize_t>(s.size());
  py::array_t<std::uint32_t> counts({f, n});
  std::copy(s.all_counts().begin(), s.all_counts().end(), counts.mutable_data());
  py::array_t<double> loss(f);
  py::array_t<double> weight(f);
  for (py::ssize_t k = 0; k < f; ++k) {
    loss.mutable_data()[k] = s.mass_loss(std::size_t(k));
    weight.mutable_data()[k] = s.weight(std::size_t(k));
  }
  py::dict d;
  d["t10"] = s.t10();
  d["relative_size"] = array_of(c.size);
  d["retained"] = array_of(c.retained);
  d["fines"] = c.fines;
  py::array_t<double> mean(n);
  for (py::ssize_t i = 0; i < n; ++i)
    mean.mutable_data()[i] = c.mean_count(std::size_t(i));
  d["mean_count"] = mean;
  d["counts"] = counts;
  d["mass_loss"] = loss;
  d["weight"] = weight;
  d["weighted"] = s.weighted();
  return d;
}

} // namespace

void bind_families(py::module_& m) {
  m.def(
      "family_set",
      [](const material& x, double t10, std::size_t count, const py::object& options,
         std::uint64_t seed, std::uint64_t uid) {
        const auto p = settings_from(options, io::family_option_names()).model.families;
        const appearance::incomplete_beta app(x.appearance);
        random::stream rng(seed, uid, 0);
        return set_dict(families::generate(t10, app.passing(t10), p, count, rng));
      },
      py::arg("material"), py::arg("t10"), py::arg("count") = 100, py::arg("options") = py::none(),
      py::arg("seed") = 0, py::arg("uid") = 0,
      R"doc(The fragment families of one t10 (%), SPEC §7, drawn from the stream (seed, uid, 0).

options: a dict of the family options by name, as dembreak-calc families takes them (ratio,
classes, min_relative_size, family_rule = "capped" | "batch" | "weighted", family_batch_size,
family_batch_tolerance, family_max_batches, family_weight_tolerance, family_weight_iterations,
family_max_families, family_min_effective_fraction). Returns a dict: t10, relative_size (D_i),
retained (w_i), fines, mean_count (μ_i), counts (families × classes, uint32), mass_loss, weight, weighted.)doc");
  m.def(
      "family_table",
      [](const material& x, const py::object& options, std::uint64_t seed) {
        static const auto names = [] {
          auto all = io::family_option_names();
          const auto& grid = io::family_table_option_names();
          all.insert(all.end(), grid.begin(), grid.end());
          return all;
        }();
        const auto o = settings_from(options, names).model;
        const families::family_table t(appearance::incomplete_beta(x.appearance), x.t10.A,
                                       o.families, o.family_table, seed);
        py::list sets;
        for (const auto& s : t.sets())
          sets.append(set_dict(s));
        return sets;
      },
      py::arg("material"), py::arg("options") = py::none(), py::arg("seed") = 0,
      R"doc(The family table of a material (SPEC §7): one family set (a dict as family_set
returns) per t10 grid value step, 2·step, ... ≤ t10_max (⌊A⌋ when 0); grid value k is drawn from
the stream (seed, k, 0), as breakage_model does with seed = derive_uid(model seed, material).

options: the family options of family_set and the grid's, as dembreak-calc family-table takes
them: t10_step, t10_max, families_per_t10, selection = "nearest" | "stochastic_rounding".)doc");
}

} // namespace dembreak::python
