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
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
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

/// Reads a data file; errors name the file and the line.
[[nodiscard]] inline data read(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in)
    throw dembreak::parse_error(file.string() + ": cannot open the file");
  const auto fail = [&](std::size_t line, const std::string& what) {
    throw dembreak::parse_error(file.string() + ":" + std::to_string(line) + ": " + what);
  };
  data d;
  std::size_t count = 0, line_no = 1;
  std::string line;
  std::getline(in, line); // the title line
  std::string section;
  std::map<std::int64_t, std::size_t> index;
  while (std::getline(in, line)) {
    ++line_no;
    const auto hash = line.find('#');
    const std::string body = line.substr(0, hash);
    std::istringstream s(body);
    std::string first;
    if (!(s >> first))
      continue;
    if (std::isalpha(static_cast<unsigned char>(first[0]))) {
      section = first;
      if (section == "Atoms" && hash != std::string::npos &&
          line.find("sphere", hash) == std::string::npos)
        fail(line_no, "Atoms section is not atom_style sphere");
      continue;
    }
    if (section.empty()) { // header
      std::istringstream h(body);
      double a = 0, b = 0;
      std::string k1, k2;
      h >> a;
      if (!(h >> k1))
        continue;
      if (k1 == "atoms")
        count = static_cast<std::size_t>(a);
      else if (k1 == "atom" && (h >> k2) && k2 == "types")
        d.types = static_cast<int>(a);
      else {
        std::istringstream h2(body);
        h2 >> a >> b >> k1 >> k2;
        for (int axis = 0; axis < 3; ++axis)
          if (k1 == std::string(1, "xyz"[axis]) + "lo") {
            d.lo[axis] = a;
            d.hi[axis] = b;
          }
      }
      continue;
    }
    std::istringstream r(body);
    if (section == "Atoms") {
      atom a;
      if (!(r >> a.id >> a.type >> a.diameter >> a.density >> a.position[0] >> a.position[1] >>
            a.position[2]))
        fail(line_no, "expected 'id type diameter density x y z'");
      if (!(a.diameter > 0.0) || !(a.density > 0.0))
        fail(line_no, "diameter and density must be > 0");
      index[a.id] = d.atoms.size();
      d.atoms.push_back(a);
    } else if (section == "Velocities") {
      std::int64_t id;
      vec3 v, w;
      if (!(r >> id >> v[0] >> v[1] >> v[2] >> w[0] >> w[1] >> w[2]))
        fail(line_no, "expected 'id vx vy vz wx wy wz'");
      const auto it = index.find(id);
      if (it == index.end())
        fail(line_no, "velocity of an unknown atom " + std::to_string(id));
      d.atoms[it->second].velocity = v;
      d.atoms[it->second].angular_velocity = w;
    }
  }
  if (d.atoms.size() != count)
    throw dembreak::parse_error(file.string() + ": header says " + std::to_string(count) +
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
}

} // namespace minidem::lammps_data
