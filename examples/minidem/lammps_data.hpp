// LAMMPS data files, atom_style sphere (as `write_data` writes them), read and written by minidem
// so that minidem and LAMMPS can start from the same packing.
//
//   N atoms / T atom types / xlo xhi / ylo yhi / zlo zhi       header
//   Atoms # sphere:  id type diameter density x y z [ix iy iz]
//   Velocities:      id vx vy vz wx wy wz                       (optional)
// Units are SI ("units si").
#pragma once

#include <dembreak/errors.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "particles.hpp"

namespace minidem::lammps_data {

struct atom {
  std::int64_t id = 0;
  int type = 1;
  double diameter = 0.0; // m
  double density = 0.0;  // kg/m³
  vec3 position = vec3::Zero();
  vec3 velocity = vec3::Zero();
  vec3 angular_velocity = vec3::Zero();
};

struct data {
  std::vector<atom> atoms; // sorted by id
  int types = 1;
  vec3 lo = vec3::Zero(), hi = vec3::Zero(); // m, the box
};

namespace detail {

/// Whether `word` begins a section of a LAMMPS data file (the sections minidem does not read are
/// skipped).
inline bool section_keyword(const std::string& word) {
  static const char* const known[] = {"Atoms",
                                      "Velocities",
                                      "Masses",
                                      "Ellipsoids",
                                      "Lines",
                                      "Triangles",
                                      "Bodies",
                                      "Bonds",
                                      "Angles",
                                      "Dihedrals",
                                      "Impropers",
                                      "Pair",
                                      "PairIJ",
                                      "Bond",
                                      "Angle",
                                      "Dihedral",
                                      "Improper",
                                      "BondBond",
                                      "BondAngle",
                                      "AngleAngle",
                                      "BondBond13",
                                      "MiddleBondTorsion",
                                      "EndBondTorsion",
                                      "AngleTorsion",
                                      "AngleAngleTorsion"};
  return std::find(std::begin(known), std::end(known), word) != std::end(known);
}

/// A whole number in [lo, hi] read from `s`, or nothing.
inline std::optional<std::int64_t> whole(std::istream& s, std::int64_t lo, std::int64_t hi) {
  std::string word;
  if (!(s >> word))
    return std::nullopt;
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), v);
  if (ec != std::errc() || end != word.data() + word.size() || v < lo || v > hi)
    return std::nullopt;
  return v;
}

/// Whether nothing but blanks is left in `s`.
inline bool at_end(std::istream& s) {
  std::string rest;
  return !(s >> rest);
}

} // namespace detail

/// Reads a data file; errors name the file and the line. The header's counts are whole numbers
/// (at most max_atoms atoms), ids are unique and ≥ 1, types within the header's, diameters and
/// densities > 0, positions finite and within ±coordinate_limit (m).
[[nodiscard]] inline data read(const std::filesystem::path& file,
                               std::size_t max_atoms = std::size_t(1) << 40) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw dembreak::parse_error(file.string() + ": is a directory, expected a LAMMPS data file");
  std::ifstream in(file);
  if (!in)
    throw dembreak::parse_error(file.string() + ": cannot open the file");
  const auto fail = [&](std::size_t line, const std::string& what) {
    throw dembreak::parse_error(file.string() + ":" + std::to_string(line) + ": " + what);
  };
  data d;
  std::optional<std::size_t> count;
  std::size_t line_no = 1;
  std::string line;
  std::getline(in, line); // the title line
  std::string section;
  std::map<std::int64_t, std::size_t> index;
  std::vector<bool> has_velocity;
  const auto finite_within = [](const vec3& x, double limit) {
    return x.allFinite() && x.cwiseAbs().maxCoeff() <= limit;
  };
  while (std::getline(in, line)) {
    ++line_no;
    const auto hash = line.find('#');
    const std::string body = line.substr(0, hash);
    std::istringstream s(body);
    std::string first;
    if (!(s >> first))
      continue;
    if (std::isalpha(static_cast<unsigned char>(first[0]))) {
      if (!detail::section_keyword(first))
        fail(line_no, "'" + first + "' is not a section of a LAMMPS data file");
      section = first;
      if (section == "Atoms" && hash != std::string::npos &&
          line.find("sphere", hash) == std::string::npos)
        fail(line_no, "Atoms section is not atom_style sphere");
      continue;
    }
    if (section.empty()) { // header
      std::istringstream h(body);
      std::string k1, k2;
      std::istringstream counted(body);
      if (const auto a = detail::whole(counted, 0, std::int64_t(max_atoms));
          a && (counted >> k1) && k1 == "atoms" && detail::at_end(counted)) {
        count = std::size_t(*a);
        continue;
      }
      std::istringstream typed(body);
      if (const auto a = detail::whole(typed, 1, 1 << 20);
          a && (typed >> k1 >> k2) && k1 == "atom" && k2 == "types") {
        d.types = int(*a);
        continue;
      }
      double a = 0, b = 0;
      if (!(h >> a >> b) || !(h >> k1 >> k2)) {
        std::istringstream other(body); // another count ("0 bonds") or the tilt ("xy xz yz")
        std::string word;
        double x = 0;
        if (!(other >> x) || !(other >> word) || word == "atoms" || word == "atom")
          fail(line_no, "expected a header line such as 'N atoms' (N a whole number in [0, " +
                            std::to_string(max_atoms) + "]), 'T atom types' (T >= 1) or 'lo hi " +
                            "xlo xhi', got '" + body + "'");
        continue;
      }
      for (int axis = 0; axis < 3; ++axis)
        if (k1 == std::string(1, "xyz"[axis]) + "lo") {
          if (!(std::abs(a) <= coordinate_limit && std::abs(b) <= coordinate_limit && a <= b))
            fail(line_no, "the box must have lo <= hi, both within ±1e6 m");
          d.lo[axis] = a;
          d.hi[axis] = b;
        }
      continue;
    }
    std::istringstream r(body);
    if (section == "Atoms") {
      atom a;
      const auto id = detail::whole(r, 1, std::numeric_limits<std::int64_t>::max());
      const auto type = detail::whole(r, 1, d.types);
      if (!id || !type ||
          !(r >> a.diameter >> a.density >> a.position[0] >> a.position[1] >> a.position[2]))
        fail(line_no, "expected 'id type diameter density x y z' (id >= 1, type in [1, " +
                          std::to_string(d.types) + "])");
      const std::vector<std::string> flags{std::istream_iterator<std::string>(r), {}};
      for (const auto& f : flags) { // image flags ix iy iz, optional
        std::istringstream one(f);
        if (flags.size() > 3 || !detail::whole(one, std::numeric_limits<std::int64_t>::min(),
                                               std::numeric_limits<std::int64_t>::max()))
          fail(line_no, "expected at most three whole image flags after 'x y z', got '" + f + "'");
      }
      a.id = *id;
      a.type = int(*type);
      if (!(a.diameter > 0.0 && a.diameter <= coordinate_limit) ||
          !(a.density > 0.0 && std::isfinite(a.density)))
        fail(line_no, "diameter must be in (0, 1e6] m and density finite and > 0");
      if (!finite_within(a.position, coordinate_limit))
        fail(line_no, "the position must be within ±1e6 m");
      if (count && d.atoms.size() >= *count)
        fail(line_no, "more atoms than the header's " + std::to_string(*count));
      if (!index.emplace(a.id, d.atoms.size()).second)
        fail(line_no, "atom id " + std::to_string(a.id) + " appears twice");
      d.atoms.push_back(a);
      has_velocity.push_back(false);
    } else if (section == "Velocities") {
      vec3 v, w;
      const auto id = detail::whole(r, 1, std::numeric_limits<std::int64_t>::max());
      if (!id || !(r >> v[0] >> v[1] >> v[2] >> w[0] >> w[1] >> w[2]) || !detail::at_end(r))
        fail(line_no, "expected 'id vx vy vz wx wy wz'");
      if (!finite_within(v, coordinate_limit) || !w.allFinite())
        fail(line_no, "velocities must be finite (|v| within 1e6 m/s)");
      const auto it = index.find(*id);
      if (it == index.end())
        fail(line_no, "velocity of an unknown atom " + std::to_string(*id));
      if (has_velocity[it->second])
        fail(line_no, "a second velocity of atom " + std::to_string(*id));
      has_velocity[it->second] = true;
      d.atoms[it->second].velocity = v;
      d.atoms[it->second].angular_velocity = w;
    }
  }
  if (!count)
    throw dembreak::parse_error(file.string() + ": the header has no 'N atoms' line");
  if (d.atoms.size() != *count)
    throw dembreak::parse_error(file.string() + ": header says " + std::to_string(*count) +
                                " atoms, the Atoms section has " + std::to_string(d.atoms.size()));
  std::sort(d.atoms.begin(), d.atoms.end(),
            [](const atom& a, const atom& b) { return a.id < b.id; });
  return d;
}

/// Writes the alive particles (type = material + 1) in a box [lo, hi].
inline void write(const std::filesystem::path& file, const particles& p, int types, const vec3& lo,
                  const vec3& hi, const std::vector<double>& densities) {
  std::ofstream out(file);
  if (!out)
    throw dembreak::parse_error(file.string() + ": cannot write the file");
  out.precision(17);
  out << "LAMMPS data file written by minidem (atom_style sphere, units si)\n\n"
      << p.count() << " atoms\n"
      << types << " atom types\n\n";
  for (int a = 0; a < 3; ++a)
    out << lo[a] << ' ' << hi[a] << ' ' << "xyz"[a] << "lo "
        << "xyz"[a] << "hi\n";
  out << "\nAtoms # sphere\n\n";
  std::size_t id = 0;
  for (std::size_t k = 0; k < p.slots(); ++k)
    if (p.alive[k])
      out << ++id << ' ' << p.material[k] + 1 << ' ' << 2.0 * p.radius[k] << ' '
          << densities[p.material[k]] << ' ' << p.position[k][0] << ' ' << p.position[k][1] << ' '
          << p.position[k][2] << " 0 0 0\n";
  out << "\nVelocities\n\n";
  id = 0;
  for (std::size_t k = 0; k < p.slots(); ++k)
    if (p.alive[k])
      out << ++id << ' ' << p.velocity[k][0] << ' ' << p.velocity[k][1] << ' ' << p.velocity[k][2]
          << ' ' << p.angular_velocity[k][0] << ' ' << p.angular_velocity[k][1] << ' '
          << p.angular_velocity[k][2] << '\n';
  out.close();
  if (!out)
    throw dembreak::parse_error(file.string() + ": writing the file failed (disk full?)");
}

} // namespace minidem::lammps_data
