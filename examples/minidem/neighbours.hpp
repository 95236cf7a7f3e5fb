// Neighbour list of minidem: linked cells and a Verlet skin (DESIGN "The reference mini-DEM").
//
// The list holds every particle pair (i < j) and particle–body pair closer than the sum of radii
// plus the skin, sorted by (i, kind, j). It stays valid while no particle has moved more than
// skin/2 since it was built and no body more than skin minus the largest particle displacement;
// rebuild() is also forced after insertion or deletion. Contact histories follow their pair from
// one list to the next (a merge of two sorted lists); per-particle incidence lists give each
// particle's pairs (to end its contacts when it is removed).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "law.hpp"
#include "particles.hpp"
#include "walls.hpp"

namespace minidem {

/// A pair of the list: particle i and particle j, or particle i and body j.
struct pair_entry {
  std::uint32_t i;
  std::uint32_t j;
  bool with_body;

  [[nodiscard]] std::uint64_t key() const {
    return (std::uint64_t{i} << 32) | (std::uint64_t{with_body} << 31) | j;
  }
};

class neighbour_list {
public:
  std::vector<pair_entry> pairs;
  std::vector<contact_law::history> history; // one per pair
  std::vector<std::uint8_t> open;            // history[c].touching(), kept apart for the hot loop
  // Incidence (CSR): the pairs of particle p are incidence[start[p] .. start[p+1]); an entry is
  // 2·pair + (1 if p is the pair's j).
  std::vector<std::uint32_t> start;
  std::vector<std::uint32_t> incidence;
  std::size_t builds = 0;

  explicit neighbour_list(double skin = 0.0) : skin_(skin) {}
  [[nodiscard]] double skin() const noexcept { return skin_; }

  /// The largest squared displacement (m²) since the last rebuild of the particles in
  /// [begin, end); for stale(), which hosts may so compute in parallel.
  [[nodiscard]] double displacement2(const particles& p, std::size_t begin, std::size_t end) const {
    double max2 = 0.0;
    for (std::size_t k = begin; k < std::min(end, reference_.size()); ++k)
      if (p.alive[k])
        max2 = std::max(max2, (p.position[k] - reference_[k]).squaredNorm());
    return max2;
  }

  /// True when some pair may have come within contact range without being listed, given
  /// displacement2 over all particles.
  [[nodiscard]] bool stale(const particles& p, const std::vector<body>& bodies,
                           double displacement2) const {
    if (p.slots() != reference_.size())
      return true;
    const double max_disp = std::sqrt(displacement2);
    if (2.0 * max_disp > skin_)
      return true;
    for (const auto& b : bodies)
      if (b.moved_since_rebuild.norm() + b.swept_since_rebuild + max_disp > skin_)
        return true;
    return false;
  }

  /// Rebuilds the list; returns the histories of touching pairs that are no longer listed
  /// (the engine ends those contacts).
  std::vector<std::pair<pair_entry, contact_law::history>> rebuild(const particles& p,
                                                                   std::vector<body>& bodies) {
    ++builds;
    const std::size_t n = p.slots();
    reference_ = p.position;
    for (auto& b : bodies) {
      b.moved_since_rebuild.setZero();
      b.swept_since_rebuild = 0.0;
    }
    build_cells(p);

    // Into the spare buffers (the last build's, kept): no allocation, no page faults, no
    // zero-fill (these were a third of a rebuild's time on the 10k bed).
    auto& fresh = spare_pairs_;
    fresh.clear();
    std::vector<std::uint32_t> near;
    for (std::size_t i = 0; i < n; ++i) {
      if (!p.alive[i])
        continue;
      near.clear();
      const vec3& x = p.position[i];
      const int cx = cell_coord(x[0], 0), cy = cell_coord(x[1], 1), cz = cell_coord(x[2], 2);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int ax = cx + dx, ay = cy + dy, az = cz + dz;
            if (ax < 0 || ay < 0 || az < 0 || ax >= dims_[0] || ay >= dims_[1] || az >= dims_[2])
              continue;
            const std::size_t c = (std::size_t(az) * dims_[1] + ay) * dims_[0] + ax;
            for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
              const std::uint32_t j = cell_items_[k];
              if (j <= i)
                continue;
              const double reach = p.radius[i] + p.radius[j] + skin_;
              if ((p.position[j] - x).squaredNorm() < reach * reach)
                near.push_back(j);
            }
          }
      std::sort(near.begin(), near.end());
      for (auto j : near)
        fresh.push_back({std::uint32_t(i), j, false});
      for (std::size_t b = 0; b < bodies.size(); ++b)
        if (bodies[b].near(x, p.radius[i], skin_))
          fresh.push_back({std::uint32_t(i), std::uint32_t(b), true});
    }

    // Carry the histories over (both lists are sorted by key).
    auto& carried = spare_history_;
    carried.clear();
    std::vector<std::pair<pair_entry, contact_law::history>> dropped;
    std::size_t o = 0;
    for (std::size_t k = 0; k < fresh.size(); ++k) {
      const auto key = fresh[k].key();
      for (; o < pairs.size() && pairs[o].key() < key; ++o)
        if (history[o].touching())
          dropped.emplace_back(pairs[o], history[o]);
      const bool kept = o < pairs.size() && pairs[o].key() == key;
      carried.push_back(kept ? history[o++] : contact_law::history{});
    }
    for (; o < pairs.size(); ++o)
      if (history[o].touching())
        dropped.emplace_back(pairs[o], history[o]);
    pairs.swap(fresh);
    history.swap(carried);
    open.resize(history.size());
    for (std::size_t k = 0; k < history.size(); ++k)
      open[k] = history[k].touching() ? 1 : 0;
    build_incidence(n);
    return dropped;
  }

  /// Clears the histories of particle `id`'s pairs (after its contacts were ended, before it is
  /// removed), so that a particle inserted later in its slot starts with none.
  void forget(std::size_t id) {
    if (id + 1 >= start.size())
      return;
    for (std::uint32_t k = start[id]; k < start[id + 1]; ++k) {
      history[incidence[k] >> 1] = {};
      open[incidence[k] >> 1] = 0;
    }
  }

private:
  friend struct checkpoint_access; // checkpoint.hpp
  int cell_coord(double x, int axis) const {
    const int c = static_cast<int>(std::floor((x - origin_[axis]) / cell_));
    return std::clamp(c, 0, dims_[axis] - 1);
  }

  void build_cells(const particles& p) {
    const std::size_t n = p.slots();
    vec3 lo = vec3::Constant(1e300), hi = vec3::Constant(-1e300);
    double r_max = 0.0;
    std::size_t alive = 0;
    for (std::size_t k = 0; k < n; ++k)
      if (p.alive[k]) {
        if (!(p.position[k].cwiseAbs().maxCoeff() <= coordinate_limit))
          throw std::runtime_error(
              "minidem: particle " + std::to_string(k) + " is at (" +
              std::to_string(p.position[k][0]) + ", " + std::to_string(p.position[k][1]) + ", " +
              std::to_string(p.position[k][2]) + "), not within ±1e6 m of the origin (the run " +
              "has blown up? a time step too large?)");
        lo = lo.cwiseMin(p.position[k]);
        hi = hi.cwiseMax(p.position[k]);
        r_max = std::max(r_max, p.radius[k]);
        ++alive;
      }
    if (alive == 0) {
      lo = hi = vec3::Zero();
    }
    // Positions within ±coordinate_limit and a finite cell: the search below ends (≤ 600 passes).
    cell_ = std::max(2.0 * r_max + skin_, 1e-12);
    if (!std::isfinite(cell_))
      throw std::runtime_error("minidem: a particle radius or the skin is not finite");
    // At most about two cells per particle: a sparse cloud gets larger cells.
    const vec3 extent = (hi - lo).cwiseMax(cell_);
    for (;;) {
      double cells = 1.0;
      for (int a = 0; a < 3; ++a)
        cells *= std::floor(extent[a] / cell_) + 1.0;
      if (cells <= 2.0 * double(alive) + 64.0)
        break;
      cell_ *= 1.26;
    }
    origin_ = lo;
    for (int a = 0; a < 3; ++a)
      dims_[a] = static_cast<int>(std::floor(extent[a] / cell_)) + 1;
    const std::size_t cells = std::size_t(dims_[0]) * dims_[1] * dims_[2];
    cell_start_.assign(cells + 1, 0);
    std::vector<std::uint32_t> cell_of(n, 0);
    for (std::size_t k = 0; k < n; ++k)
      if (p.alive[k]) {
        const vec3& x = p.position[k];
        cell_of[k] = std::uint32_t(
            (std::size_t(cell_coord(x[2], 2)) * dims_[1] + cell_coord(x[1], 1)) * dims_[0] +
            cell_coord(x[0], 0));
        ++cell_start_[cell_of[k] + 1];
      }
    for (std::size_t c = 0; c < cells; ++c)
      cell_start_[c + 1] += cell_start_[c];
    cell_items_.resize(alive);
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t k = 0; k < n; ++k)
      if (p.alive[k])
        cell_items_[fill[cell_of[k]]++] = std::uint32_t(k);
  }

  void build_incidence(std::size_t n) {
    start.assign(n + 1, 0);
    for (const auto& e : pairs) {
      ++start[e.i + 1];
      if (!e.with_body)
        ++start[e.j + 1];
    }
    for (std::size_t k = 0; k < n; ++k)
      start[k + 1] += start[k];
    incidence.resize(start[n]);
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t c = 0; c < pairs.size(); ++c) {
      incidence[fill[pairs[c].i]++] = std::uint32_t(2 * c);
      if (!pairs[c].with_body)
        incidence[fill[pairs[c].j]++] = std::uint32_t(2 * c + 1);
    }
  }

  double skin_;
  double cell_ = 1.0;
  vec3 origin_ = vec3::Zero();
  int dims_[3] = {1, 1, 1};
  std::vector<std::uint32_t> cell_start_, cell_items_;
  std::vector<vec3> reference_;
  std::vector<pair_entry> spare_pairs_;             // the list before the last rebuild
  std::vector<contact_law::history> spare_history_; // its histories
};

} // namespace minidem
