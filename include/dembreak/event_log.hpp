// The breakage model's record of what happened (SPEC §8–10): per breakage and per damage, with
// CSV writers for hosts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <vector>

namespace dembreak {

/// Which rule broke a particle.
enum class breakage_rule { impact, compression };

struct breakage_record {
  std::uint64_t uid; // of the parent
  std::size_t material;
  double size;                // m
  double mass;                // kg
  double e_ef;                // J, effective energy: the stressing event's (compression.hpp)
  double t10;                 // %, of III.6
  double table_t10;           // %, of the family set used
  std::size_t family;         // index in that set
  std::size_t fragments;      // number inserted
  double mass_error;          // |m_p − Σ m_j − banked − lost| / m_p
  double max_sibling_overlap; // m
  double sibling_energy;      // J, elastic energy stored in sibling overlaps
  breakage_rule rule;
  double time;     // s, the host's time (breakage_model::set_time) when it was replaced
  double absorbed; // J, what it had absorbed from its loading contacts then (E_comp, or the
                   // contact's E_ef for an impact)
  double capacity; // J, its Ef·m_p then
};

struct damage_record {
  std::uint64_t uid;
  double ratio;           // x = E_ef/(Ef·m_p)
  double damage;          // D
  double fracture_energy; // J/kg, Ef after damage
};

/// What happened, for a host to read or write to CSV.
struct event_log {
  std::vector<breakage_record> breakages;
  std::vector<damage_record> damages;

  void write_breakages_csv(std::ostream& out) const {
    write_breakages_header(out);
    write_breakages_rows(out);
  }
  void write_damages_csv(std::ostream& out) const {
    write_damages_header(out);
    write_damages_rows(out);
  }

  // The header and the rows apart, for a host that appends the records as it takes them
  // (breakage_model::take_log) instead of keeping them all.
  static void write_breakages_header(std::ostream& out) {
    out << "uid,material,size,mass,e_ef,t10,table_t10,family,fragments,mass_error,"
           "max_sibling_overlap,sibling_energy,rule,time,e_absorbed,capacity\n";
  }
  static void write_damages_header(std::ostream& out) {
    out << "uid,ratio,damage,fracture_energy\n";
  }
  void write_breakages_rows(std::ostream& out) const {
    out.precision(17);
    for (const auto& b : breakages)
      out << b.uid << ',' << b.material << ',' << b.size << ',' << b.mass << ',' << b.e_ef << ','
          << b.t10 << ',' << b.table_t10 << ',' << b.family << ',' << b.fragments << ','
          << b.mass_error << ',' << b.max_sibling_overlap << ',' << b.sibling_energy << ','
          << (b.rule == breakage_rule::impact ? "impact" : "compression") << ',' << b.time << ','
          << b.absorbed << ',' << b.capacity << '\n';
  }
  void write_damages_rows(std::ostream& out) const {
    out.precision(17);
    for (const auto& d : damages)
      out << d.uid << ',' << d.ratio << ',' << d.damage << ',' << d.fracture_energy << '\n';
  }
};

} // namespace dembreak
