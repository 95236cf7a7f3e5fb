// Triangle-mesh surfaces for a host's sphere–wall contacts: the mesh (shared vertices), its
// checks, a uniform grid of the triangles' bounding boxes, and the closest point of the surface
// to a sphere's centre.
//
// Contact scheme: one contact per sphere and surface, at the surface's point closest to the
// centre (the deepest overlap) — the single-contact scheme for convex patches. The closest point
// lies on a face, an edge or a vertex (Ericson 2005, Real-Time Collision Detection §5.1.5); the
// normal is the direction from that point to the centre (the face's normal on a face), the
// overlap r − distance. A sphere that touches several triangles of one surface (two faces
// meeting at an edge, the triangles around a vertex, a face and its neighbour's edge) so gets
// one contact, never one per triangle; on a flat surface made of many triangles the contact is
// that of the analytic plane, with no jump at edges and vertices and one tangential history
// throughout. The feature-filtering schemes (Kremmer & Favier 2001; Hu et al. 2013: an edge or
// vertex contact is discarded when a face or edge of the same surface in contact shares it)
// give the same single contact on a convex surface, and several on a concave one; here a
// concave surface (a groove a sphere may touch on two sides at once) gives only its deepest
// contact, so give such a geometry as several convex surfaces (a crusher's plates, one surface
// each). The surface is two-sided and need not be closed.
//
// The grid: cells of about the mean size of a triangle's box, each listing the triangles whose
// box meets it; a query looks at the cells the sphere's reach meets, so a mesh of a few
// thousand triangles costs a few triangles per query.
#pragma once

#include <dembreak/errors.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace dembreak::host {

/// A triangle mesh: vertices and, per triangle, three vertex indices (counter-clockwise seen
/// from the side its normal points to).
struct triangle_mesh {
  std::vector<Eigen::Vector3d> vertices;               // m
  std::vector<std::array<std::uint32_t, 3>> triangles; // indices into vertices
};

/// Throws invalid_parameter naming `source` and the triangle unless every index is in range,
/// every vertex finite and every triangle non-degenerate (area > 1e-12 of its longest edge²).
inline void check_mesh(const triangle_mesh& m, const std::string& source) {
  if (m.triangles.empty())
    throw invalid_parameter(source + ": the mesh has no triangles");
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    const std::string where = source + ": triangle " + std::to_string(t + 1);
    for (int k = 0; k < 3; ++k) {
      if (tri[k] >= m.vertices.size())
        throw invalid_parameter(where + ": vertex index " + std::to_string(tri[k]) +
                                " is out of range [0, " + std::to_string(m.vertices.size()) + ")");
      if (!m.vertices[tri[k]].allFinite())
        throw invalid_parameter(where + ": vertex " + std::to_string(k + 1) + " is not finite");
    }
    const Eigen::Vector3d &a = m.vertices[tri[0]], &b = m.vertices[tri[1]], &c = m.vertices[tri[2]];
    const double longest =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    const double twice_area = (b - a).cross(c - a).norm();
    if (!(twice_area > 2e-12 * longest))
      throw invalid_parameter(where + " is degenerate (area " + std::to_string(0.5 * twice_area) +
                              " m² for a longest edge of " + std::to_string(std::sqrt(longest)) +
                              " m)");
  }
}

/// The point of a surface closest to a query point.
struct surface_point {
  enum class feature : std::uint8_t { face, edge, vertex };
  double distance;        // m, from the query point (≥ 0)
  Eigen::Vector3d point;  // m, on the surface
  Eigen::Vector3d normal; // -, unit, from the surface to the query point
  std::uint32_t triangle; // the triangle it lies on (the lowest index of those tied)
  feature where;
};

/// A mesh with its grid, for closest-point queries (see the top of this header).
class mesh_surface {
public:
  using vec3 = Eigen::Vector3d;

  /// Checks the mesh (check_mesh) and builds its grid.
  mesh_surface(triangle_mesh m, const std::string& source) : mesh_(std::move(m)) {
    check_mesh(mesh_, source);
    lo_ = vec3::Constant(std::numeric_limits<double>::infinity());
    hi_ = -lo_;
    for (const auto& v : mesh_.vertices)
      lo_ = lo_.cwiseMin(v), hi_ = hi_.cwiseMax(v);
    normals_.reserve(mesh_.triangles.size());
    boxes_.reserve(mesh_.triangles.size());
    double size = 0.0; // mean largest box extent of a triangle
    for (const auto& t : mesh_.triangles) {
      const vec3 &a = vertex(t, 0), &b = vertex(t, 1), &c = vertex(t, 2);
      normals_.push_back((b - a).cross(c - a).normalized());
      boxes_.push_back({a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c)});
      size += (boxes_.back()[1] - boxes_.back()[0]).maxCoeff();
    }
    size /= double(mesh_.triangles.size());
    const vec3 extent = hi_ - lo_;
    cell_ = std::max(size, 1e-9 * extent.maxCoeff());
    for (;;) { // at most about 8 cells per triangle
      double cells = 1.0;
      for (int a = 0; a < 3; ++a)
        cells *= std::floor(extent[a] / cell_) + 1.0;
      if (cells <= 8.0 * double(mesh_.triangles.size()) + 64.0)
        break;
      cell_ *= 1.26;
    }
    for (int a = 0; a < 3; ++a)
      dims_[a] = int(std::floor(extent[a] / cell_)) + 1;
    const std::size_t cells = std::size_t(dims_[0]) * std::size_t(dims_[1]) * dims_[2];
    start_.assign(cells + 1, 0);
    const auto each_cell = [&](std::size_t t, auto&& visit) {
      const auto& tri = mesh_.triangles[t];
      const vec3 a = vertex(tri, 0).cwiseMin(vertex(tri, 1)).cwiseMin(vertex(tri, 2));
      const vec3 b = vertex(tri, 0).cwiseMax(vertex(tri, 1)).cwiseMax(vertex(tri, 2));
      std::array<int, 3> from{}, to{};
      for (int k = 0; k < 3; ++k)
        from[k] = coord(a[k], k), to[k] = coord(b[k], k);
      for (int z = from[2]; z <= to[2]; ++z)
        for (int y = from[1]; y <= to[1]; ++y)
          for (int x = from[0]; x <= to[0]; ++x)
            visit((std::size_t(z) * dims_[1] + y) * dims_[0] + x);
    };
    for (std::size_t t = 0; t < mesh_.triangles.size(); ++t)
      each_cell(t, [&](std::size_t c) { ++start_[c + 1]; });
    for (std::size_t c = 0; c < cells; ++c)
      start_[c + 1] += start_[c];
    items_.resize(start_[cells]);
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t t = 0; t < mesh_.triangles.size(); ++t)
      each_cell(t, [&](std::size_t c) { items_[fill[c]++] = std::uint32_t(t); });
  }

  [[nodiscard]] const triangle_mesh& mesh() const noexcept { return mesh_; }
  [[nodiscard]] const vec3& lower() const noexcept { return lo_; }
  [[nodiscard]] const vec3& upper() const noexcept { return hi_; }
  /// The unit normal of triangle t ((b − a) × (c − a), normalised).
  [[nodiscard]] const vec3& normal(std::size_t t) const { return normals_[t]; }
  /// The largest distance of a vertex from a point (m): how far the surface reaches from it.
  [[nodiscard]] double reach_from(const vec3& c) const {
    double r2 = 0.0;
    for (const auto& v : mesh_.vertices)
      r2 = std::max(r2, (v - c).squaredNorm());
    return std::sqrt(r2);
  }

  /// The surface's point closest to x, if it is within `reach` (m); ties go to the lowest
  /// triangle index. Thread-safe (no scratch).
  [[nodiscard]] std::optional<surface_point> closest(const vec3& x, double reach) const {
    search best(reach);
    each_near(x, reach, [&](std::uint32_t t) { consider(x, t, best); });
    return found(x, best);
  }

  /// The same among the given triangles only (a host's list of those near x, from near()).
  [[nodiscard]] std::optional<surface_point> closest(const vec3& x, double reach,
                                                     std::span<const std::uint32_t> among) const {
    search best(reach);
    for (const auto t : among)
      consider(x, t, best);
    return found(x, best);
  }

  /// Appends to `out` the triangles within `reach` of x (m), each once, in index order.
  void near(const vec3& x, double reach, std::vector<std::uint32_t>& out) const {
    const std::size_t from = out.size();
    each_near(x, reach, [&](std::uint32_t t) {
      if (box_distance2(x, t) < reach * reach &&
          (x - closest_on_triangle(x, t).first).squaredNorm() < reach * reach)
        out.push_back(t);
    });
    std::sort(out.begin() + std::ptrdiff_t(from), out.end());
    out.erase(std::unique(out.begin() + std::ptrdiff_t(from), out.end()), out.end());
  }

private:
  static constexpr std::uint32_t no_triangle = std::numeric_limits<std::uint32_t>::max();

  const vec3& vertex(const std::array<std::uint32_t, 3>& t, int k) const {
    return mesh_.vertices[t[k]];
  }
  /// The best triangle so far of a closest-point search.
  struct search {
    explicit search(double reach) : best2(reach * reach) {}
    double best2;
    std::uint32_t triangle = no_triangle;
    vec3 point = vec3::Zero();
    surface_point::feature where = surface_point::feature::face;
  };

  /// Calls visit(t) for every triangle t listed in a grid cell within `reach` of x (a triangle
  /// may come more than once).
  template <class Visit> void each_near(const vec3& x, double reach, const Visit& visit) const {
    std::array<int, 3> from{}, to{};
    for (int k = 0; k < 3; ++k) {
      if (x[k] + reach < lo_[k] || x[k] - reach > hi_[k])
        return;
      from[k] = coord(x[k] - reach, k), to[k] = coord(x[k] + reach, k);
    }
    for (int z = from[2]; z <= to[2]; ++z)
      for (int y = from[1]; y <= to[1]; ++y)
        for (int xx = from[0]; xx <= to[0]; ++xx) {
          const std::size_t c = (std::size_t(z) * dims_[1] + y) * dims_[0] + xx;
          for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k)
            visit(items_[k]);
        }
  }

  /// Triangle t into the search for the point closest to x.
  void consider(const vec3& x, std::uint32_t t, search& best) const {
    if (t == best.triangle || box_distance2(x, t) > best.best2)
      return;
    const auto [q, f] = closest_on_triangle(x, t);
    const double d2 = (x - q).squaredNorm();
    if (d2 < best.best2 || (d2 == best.best2 && t < best.triangle))
      best.best2 = d2, best.triangle = t, best.point = q, best.where = f;
  }

  /// The closest point of a finished search, with its distance and normal.
  std::optional<surface_point> found(const vec3& x, const search& best) const {
    if (best.triangle == no_triangle)
      return std::nullopt;
    const auto t = best.triangle;
    surface_point s{0.0, best.point, normals_[t], t, best.where};
    if (best.where == surface_point::feature::face) {
      // As for an analytic plane: the signed height above the face.
      const double h = (x - vertex(mesh_.triangles[t], 0)).dot(normals_[t]);
      s.distance = std::abs(h);
      s.point = x - h * normals_[t];
      if (h < 0.0)
        s.normal = -s.normal;
    } else {
      const vec3 d = x - best.point;
      s.distance = d.norm();
      if (s.distance > 0.0)
        s.normal = d / s.distance;
    }
    return s;
  }

  /// The squared distance from x to triangle t's bounding box.
  double box_distance2(const vec3& x, std::uint32_t t) const {
    const auto& [lo, hi] = boxes_[t];
    return (lo - x).cwiseMax(x - hi).cwiseMax(0.0).squaredNorm();
  }
  int coord(double x, int axis) const {
    return std::clamp(int(std::floor((x - lo_[axis]) / cell_)), 0, dims_[axis] - 1);
  }

  /// The point of triangle t closest to p and the feature it lies on (Ericson 2005, §5.1.5).
  std::pair<vec3, surface_point::feature> closest_on_triangle(const vec3& p,
                                                              std::uint32_t t) const {
    using f = surface_point::feature;
    const auto& tri = mesh_.triangles[t];
    const vec3 &a = vertex(tri, 0), &b = vertex(tri, 1), &c = vertex(tri, 2);
    const vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0.0 && d2 <= 0.0)
      return {a, f::vertex};
    const vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0.0 && d4 <= d3)
      return {b, f::vertex};
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
      return {a + (d1 / (d1 - d3)) * ab, f::edge};
    const vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0.0 && d5 <= d6)
      return {c, f::vertex};
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
      return {a + (d2 / (d2 - d6)) * ac, f::edge};
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
      return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), f::edge};
    const double denom = 1.0 / (va + vb + vc);
    return {a + ab * (vb * denom) + ac * (vc * denom), f::face};
  }

  triangle_mesh mesh_;
  std::vector<vec3> normals_;
  std::vector<std::array<vec3, 2>> boxes_; // per triangle: its bounding box
  vec3 lo_, hi_;
  double cell_ = 1.0;
  int dims_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_, items_; // CSR: triangles of cell c
};

} // namespace dembreak::host
