// Outputs of minidem: particle snapshots as CSV and legacy VTK (POLYDATA points with radius,
// velocity, material and uid, for ParaView's Glyph filter), and the run summary as JSON.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "engine.hpp"

namespace minidem::output {

inline std::string numbered(const std::filesystem::path& dir, const char* stem, std::size_t k,
                            const char* ext) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%08zu.%s", stem, k, ext);
  return (dir / name).string();
}

inline std::ofstream open(const std::string& file) {
  std::ofstream out(file);
  if (!out)
    throw std::runtime_error("minidem: cannot write " + file);
  out.precision(10);
  return out;
}

/// Closes `out`; throws if anything written to `file` was lost (a full disk, /dev/full).
inline void close(std::ofstream& out, const std::string& file) {
  out.close();
  if (!out)
    throw std::runtime_error("minidem: writing " + file + " failed (disk full?)");
}

/// Writes `text` to `file`, checked (open and close).
inline void write_text(const std::string& file, const std::string& text) {
  auto out = open(file);
  out << text;
  close(out, file);
}

/// id,uid,origin,material,radius,mass,fracture_energy,x,y,z,vx,vy,vz,wx,wy,wz of the alive
/// particles (origin: uid of the particle it was broken from; fracture_energy: Ef in J/kg, 0
/// without breakage).
inline void write_csv(const std::string& file, const particles& p) {
  auto out = open(file);
  out << "id,uid,origin,material,radius,mass,fracture_energy,x,y,z,vx,vy,vz,wx,wy,wz\n";
  for (std::size_t k = 0; k < p.slots(); ++k) {
    if (!p.alive[k])
      continue;
    out << k << ',' << p.state[k].uid << ',' << p.origin[k] << ',' << p.material[k] << ','
        << p.radius[k] << ',' << p.mass[k] << ',' << p.state[k].fracture_energy;
    for (const auto* v : {&p.position[k], &p.velocity[k], &p.angular_velocity[k]})
      out << ',' << (*v)[0] << ',' << (*v)[1] << ',' << (*v)[2];
    out << '\n';
  }
  close(out, file);
}

/// material,upper_edge,mass of every class of the fines bank (SPEC §8), the pan's upper edge last.
inline void write_fines_csv(const std::string& file, const dembreak::mass_balance::bank& bank,
                            const std::vector<material>& materials) {
  auto out = open(file);
  out << "material,upper_edge,mass\n";
  for (std::size_t m = 0; m < bank.materials(); ++m) {
    const auto mass = bank.mass(m);
    for (std::size_t k = 0; k < mass.size(); ++k)
      out << materials[m].name << ',' << bank.upper_edge(k) << ',' << mass[k] << '\n';
  }
  close(out, file);
}

/// The header of history.csv: time, particles, broken, then per body its force (N; a plane: the
/// compressive force −F·n, a ball: |F|) and its travel (m; a piston's distance so far, else 0).
inline void write_history_header(std::ofstream& out, const engine& e) {
  out << "time,particles,broken";
  for (const auto& b : e.bodies())
    out << ',' << b.name << " force," << b.name << " travel";
  out << '\n';
}

/// One row of history.csv (see write_history_header).
inline void write_history_row(std::ofstream& out, const engine& e) {
  out << e.time() << ',' << e.store().count() << ',' << e.broken();
  for (const auto& b : e.bodies()) {
    const double f =
        b.kind == body::shape::plane ? -b.ball.force.dot(b.wall.normal) : b.ball.force.norm();
    out << ',' << f << ',' << b.travelled;
  }
  out << '\n';
}

/// Whether the engine has walls (planes or meshes), which walls.csv lists.
inline bool has_walls(const engine& e) {
  return std::any_of(e.bodies().begin(), e.bodies().end(),
                     [](const body& b) { return b.kind != body::shape::sphere; });
}

/// The header of walls.csv: per wall (plane or mesh) and row, the loads of its contacts
/// (walls.hpp, wall_load): force on the wall (N), torque about its motion's centre (N·m), power
/// given to the particles Σ F·v (W).
inline void write_walls_header(std::ofstream& out) {
  out << "time,name,Fx,Fy,Fz,Tx,Ty,Tz,power\n";
}

/// The rows of walls.csv now, one per wall (see write_walls_header).
inline void write_walls_rows(std::ofstream& out, const engine& e) {
  for (const auto& b : e.bodies()) {
    if (b.kind == body::shape::sphere)
      continue;
    out << e.time() << ',' << b.name;
    for (const auto* v : {&b.load.force, &b.load.torque})
      out << ',' << (*v)[0] << ',' << (*v)[1] << ',' << (*v)[2];
    out << ',' << b.load.power << '\n';
  }
}

/// Legacy VTK POLYDATA: one vertex per alive particle.
inline void write_vtk(const std::string& file, const particles& p, double time) {
  auto out = open(file);
  const std::size_t n = p.count();
  out << "# vtk DataFile Version 3.0\nminidem particles t = " << time
      << "\nASCII\nDATASET POLYDATA\nPOINTS " << n << " double\n";
  for (std::size_t k = 0; k < p.slots(); ++k)
    if (p.alive[k])
      out << p.position[k][0] << ' ' << p.position[k][1] << ' ' << p.position[k][2] << '\n';
  out << "VERTICES " << n << ' ' << 2 * n << '\n';
  for (std::size_t k = 0; k < n; ++k)
    out << "1 " << k << '\n';
  out << "POINT_DATA " << n << "\nSCALARS radius double 1\nLOOKUP_TABLE default\n";
  for (std::size_t k = 0; k < p.slots(); ++k)
    if (p.alive[k])
      out << p.radius[k] << '\n';
  out << "SCALARS material int 1\nLOOKUP_TABLE default\n";
  for (std::size_t k = 0; k < p.slots(); ++k)
    if (p.alive[k])
      out << p.material[k] << '\n';
  out << "VECTORS velocity double\n";
  for (std::size_t k = 0; k < p.slots(); ++k)
    if (p.alive[k])
      out << p.velocity[k][0] << ' ' << p.velocity[k][1] << ' ' << p.velocity[k][2] << '\n';
  close(out, file);
}

/// The time the timed steps of a run took (s): wall clock, and the process's CPU time (all its
/// threads; on one thread far less sensitive to what else the machine runs).
struct run_time {
  double wall = 0.0, cpu = 0.0;
};

/// The summary of a run: steps, simulated_time, particles, broken, mass, energies, speed.
/// `particle_steps` is Σ particles over the steps `time` measured (a resumed run's own), which
/// gives the speed; `total_particle_steps` that over the run's steps from its start.
inline nlohmann::json summary(const engine& e, std::size_t particles_start, run_time time,
                              std::size_t particle_steps, std::size_t total_particle_steps) {
  const double wall_time = time.wall;
  double banked = 0.0, lost = 0.0;
  if (const auto* m = e.model()) {
    const auto t = m->ledger().totals();
    banked = t.banked;
    lost = t.lost;
  }
  const auto d = e.dissipated();
  auto walls = nlohmann::json::array(); // the work each wall did on the particles (J)
  for (const auto& b : e.bodies())
    if (b.kind != body::shape::sphere)
      walls.push_back({{"name", b.name}, {"work", b.load.work}});
  return {
      {"steps", e.steps()},
      {"simulated_time", e.time()},
      {"time_step", e.last_time_step()},
      {"particles_start", particles_start},
      {"particles_end", e.store().count()},
      {"broken", e.broken()},
      {"mass",
       {{"initial", e.added_mass()},
        {"particles", e.particle_mass()},
        {"fines", banked},
        {"lost", lost + e.removed_mass()}}},
      {"dissipated_energy", {{"normal", d.normal}, {"tangential", d.tangential}}},
      {"kinetic_energy", e.kinetic_energy()},
      {"walls", walls},
      {"open_contacts", e.contacts()},
      {"neighbour_builds", e.neighbour_builds()},
      {"threads", e.options().threads},
      {"particle_steps", total_particle_steps},
      {"wall_time", wall_time},
      {"cpu_time", time.cpu},
      {"particle_steps_per_second", wall_time > 0.0 ? double(particle_steps) / wall_time : 0.0}};
}

} // namespace minidem::output
