// STL files (ASCII and binary) read into a triangle_mesh (mesh.hpp) with shared vertices.
//
// Binary: an 80-byte header, a little-endian uint32 triangle count n, then n records of 50 bytes
// (normal, three vertices as little-endian float32, a 2-byte attribute); the file is binary when
// its size is exactly 84 + 50 n. ASCII: `solid [name]`, then per triangle `facet normal nx ny
// nz`, `outer loop`, three `vertex x y z`, `endloop`, `endfacet`, and `endsolid [name]`; several
// solids may follow one another. The facet normals are ignored: a triangle's normal follows from
// its vertices' order. Vertices with identical coordinates are merged (the mesh's edges and
// vertices are shared by index). Coordinates are multiplied by `scale` (e.g. 0.001 for a file in
// mm).
//
// A bad file is refused with a dembreak::parse_error naming the file and the triangle (and the
// line, ASCII) and what is wrong: a truncated binary file, a triangle count that does not match
// the size, a NaN or infinite vertex, a degenerate triangle (check_mesh), a loop without three
// vertices, a missing keyword. The triangle count is checked against `max_triangles` before
// anything is allocated for the triangles.
#pragma once

#include <dembreak/errors.hpp>
#include <dembreak/host/mesh.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace dembreak::host::stl {

/// The limits of read().
struct limits {
  std::size_t max_triangles = 20'000'000;
};

namespace detail {

/// Raw triangles (three vertices each) into a mesh with shared vertices, after checking each
/// vertex is finite; `where(t)` names triangle t for the messages.
template <class Where>
triangle_mesh weld(const std::vector<std::array<Eigen::Vector3d, 3>>& raw, double scale,
                   const std::string& file, const Where& where) {
  triangle_mesh m;
  m.triangles.reserve(raw.size());
  std::map<std::array<double, 3>, std::uint32_t> index;
  for (std::size_t t = 0; t < raw.size(); ++t) {
    std::array<std::uint32_t, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d v = scale * raw[t][k];
      if (!v.allFinite())
        throw parse_error(file + ": " + where(t) + ": vertex " + std::to_string(k + 1) +
                          " is not finite (" + std::to_string(raw[t][k].x()) + ", " +
                          std::to_string(raw[t][k].y()) + ", " + std::to_string(raw[t][k].z()) +
                          ")");
      const auto [it, fresh] =
          index.try_emplace({v.x(), v.y(), v.z()}, std::uint32_t(m.vertices.size()));
      if (fresh)
        m.vertices.push_back(v);
      tri[k] = it->second;
    }
    m.triangles.push_back(tri);
  }
  try {
    check_mesh(m, file);
  } catch (const invalid_parameter& e) {
    throw parse_error(e.what());
  }
  return m;
}

inline std::uint32_t le32(const unsigned char* b) {
  return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 |
         std::uint32_t(b[3]) << 24;
}

inline triangle_mesh binary(const std::string& bytes, double scale, const std::string& file) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t n = le32(b + 80);
  std::vector<std::array<Eigen::Vector3d, 3>> raw(n);
  for (std::size_t t = 0; t < n; ++t) {
    const unsigned char* r = b + 84 + 50 * t + 12; // past the normal
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a)
        raw[t][k][a] = double(std::bit_cast<float>(le32(r + 12 * k + 4 * a)));
  }
  return weld(raw, scale, file, [](std::size_t t) { return "triangle " + std::to_string(t + 1); });
}

/// Whitespace-separated words of an ASCII STL, with their line numbers.
class words {
public:
  explicit words(std::string_view text) : text_(text) {}
  /// The next word, empty at the end.
  std::string_view next() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      line_ += text_[pos_] == '\n' ? 1 : 0;
      ++pos_;
    }
    const std::size_t from = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_])))
      ++pos_;
    return text_.substr(from, pos_ - from);
  }
  /// The rest of the current line (a solid's name).
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n')
      ++pos_;
  }
  [[nodiscard]] std::size_t line() const noexcept { return line_; }

private:
  std::string_view text_;
  std::size_t pos_ = 0, line_ = 1;
};

inline triangle_mesh ascii(const std::string& text, double scale, const std::string& file,
                           const limits& lim) {
  words w(text);
  std::vector<std::array<Eigen::Vector3d, 3>> raw;
  std::vector<std::size_t> lines; // of each facet
  const auto fail = [&](const std::string& what) {
    throw parse_error(file + ": line " + std::to_string(w.line()) + " (triangle " +
                      std::to_string(raw.size() + 1) + "): " + what);
  };
  const auto expect = [&](std::string_view word) {
    const auto got = w.next();
    if (got != word)
      fail("expected '" + std::string(word) + "', got " +
           (got.empty() ? std::string("the end of the file (truncated?)")
                        : "'" + std::string(got) + "'"));
  };
  const auto number = [&] {
    const auto s = w.next();
    double v = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size())
      fail("expected a number, got '" + std::string(s) + "'");
    return v;
  };
  auto word = w.next();
  if (word != "solid")
    fail("an ASCII STL starts with 'solid'");
  while (word == "solid") {
    w.skip_line();
    for (;;) {
      const auto key = w.next();
      if (key == "endsolid") {
        w.skip_line();
        break;
      }
      if (key != "facet")
        fail("expected 'facet' or 'endsolid', got " +
             (key.empty() ? std::string("the end of the file (truncated?)")
                          : "'" + std::string(key) + "'"));
      if (raw.size() >= lim.max_triangles)
        fail("more than " + std::to_string(lim.max_triangles) + " triangles");
      expect("normal");
      for (int a = 0; a < 3; ++a)
        (void)number();
      expect("outer");
      expect("loop");
      std::array<Eigen::Vector3d, 3> tri;
      int count = 0;
      for (auto v = w.next(); v != "endloop"; v = w.next()) {
        if (v != "vertex")
          fail("expected 'vertex' or 'endloop', got " +
               (v.empty() ? std::string("the end of the file (truncated?)")
                          : "'" + std::string(v) + "'"));
        if (count == 3)
          fail("a loop with more than 3 vertices (a triangle has 3)");
        for (int a = 0; a < 3; ++a)
          tri[count][a] = number();
        ++count;
      }
      if (count != 3)
        fail("a loop with " + std::to_string(count) + " vertices (a triangle has 3)");
      expect("endfacet");
      raw.push_back(tri);
      lines.push_back(w.line());
    }
    word = w.next();
  }
  if (!word.empty())
    fail("expected 'solid' or the end of the file, got '" + std::string(word) + "'");
  return weld(raw, scale, file, [&](std::size_t t) {
    return "triangle " + std::to_string(t + 1) + " (ending on line " + std::to_string(lines[t]) +
           ")";
  });
}

} // namespace detail

/// Reads an STL file, ASCII or binary (see the top of this header); coordinates × scale.
[[nodiscard]] inline triangle_mesh read(const std::filesystem::path& path, double scale = 1.0,
                                        const limits& lim = {}) {
  const std::string file = path.string();
  require(scale > 0.0 && std::isfinite(scale), "STL scale", scale, "> 0 and finite");
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec)
    throw parse_error(file + ": cannot read the file (" + ec.message() + ")");
  // Within the limit, an ASCII triangle takes at least ~ 60 bytes, a binary one 50.
  if (size > 84 + 1000 * std::uintmax_t(lim.max_triangles))
    throw parse_error(file + ": " + std::to_string(size) + " bytes, more than " +
                      std::to_string(lim.max_triangles) + " triangles can take");
  std::ifstream in(path, std::ios::binary);
  std::string bytes(std::size_t(size), '\0');
  if (!in || !in.read(bytes.data(), std::streamsize(size)))
    throw parse_error(file + ": cannot read the file");
  std::size_t start = 0;
  while (start < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[start])))
    ++start;
  const bool says_solid = bytes.compare(start, 5, "solid") == 0;
  if (size >= 84) {
    const std::uint64_t n = detail::le32(reinterpret_cast<const unsigned char*>(bytes.data()) + 80);
    const std::uint64_t expected = 84 + 50 * n;
    if (expected == size) {
      if (n > lim.max_triangles)
        throw parse_error(file + ": " + std::to_string(n) + " triangles, more than the limit " +
                          std::to_string(lim.max_triangles));
      if (n == 0)
        throw parse_error(file + ": a binary STL with no triangles");
      return detail::binary(bytes, scale, file);
    }
    if (!says_solid)
      throw parse_error(file + ": binary STL " +
                        std::string(size < expected ? "truncated" : "with extra bytes") +
                        ": its count says " + std::to_string(n) + " triangles (" +
                        std::to_string(expected) + " bytes), the file has " + std::to_string(size) +
                        " bytes (room for " + std::to_string((size - 84) / 50) + " triangles)");
  } else if (!says_solid) {
    throw parse_error(file + ": binary STL truncated: " + std::to_string(size) +
                      " bytes, its header and count alone take 84");
  }
  if (std::memchr(bytes.data(), '\0', bytes.size()) != nullptr)
    throw parse_error(file + ": starts with 'solid' but holds binary data, and its size " +
                      std::to_string(size) +
                      " bytes is not 84 + 50 × its triangle count (a truncated binary STL?)");
  return detail::ascii(bytes, scale, file, lim);
}

} // namespace dembreak::host::stl
