// Registers the dembreak styles with LAMMPS's plugin loader (`plugin load dembreakplugin.so`).
#include "fix_dembreak.h"
#include "fix_dembreak_discharge.h"
#include "fix_dembreak_feed.h"
#include "fix_dembreak_wall.h"
#include "pair_granular_dembreak.h"

#include "lammpsplugin.h"
#include "version.h"

using namespace LAMMPS_NS;

namespace {

Pair* make_pair(LAMMPS* lmp) {
  return new PairGranularDembreak(lmp);
}
Fix* make_fix(LAMMPS* lmp, int argc, char** argv) {
  return new FixDembreak(lmp, argc, argv);
}
Fix* make_wall(LAMMPS* lmp, int argc, char** argv) {
  return new FixDembreakWall(lmp, argc, argv);
}
Fix* make_feed(LAMMPS* lmp, int argc, char** argv) {
  return new FixDembreakFeed(lmp, argc, argv);
}
Fix* make_discharge(LAMMPS* lmp, int argc, char** argv) {
  return new FixDembreakDischarge(lmp, argc, argv);
}

} // namespace

extern "C" __attribute__((visibility("default"))) void lammpsplugin_init(void* lmp, void* handle,
                                                                         void* regfunc) {
  auto reg = reinterpret_cast<lammpsplugin_regfunc>(regfunc);
  lammpsplugin_t p{};
  p.version = LAMMPS_VERSION;
  p.handle = handle;
  p.author = "dembreak";

  p.style = "pair";
  p.name = "granular/dembreak";
  p.info = "Hertz-Mindlin with dissipated-energy accounting for dembreak (SPEC 13)";
  p.creator.v1 = reinterpret_cast<lammpsplugin_factory1*>(&make_pair);
  reg(&p, lmp);

  p.style = "fix";
  p.name = "dembreak";
  p.info = "dembreak particle breakage (UFRJ/Tavares model)";
  p.creator.v2 = reinterpret_cast<lammpsplugin_factory2*>(&make_fix);
  reg(&p, lmp);

  p.name = "dembreak/wall";
  p.info = "plane wall with the dembreak contact law and energy accounting";
  p.creator.v2 = reinterpret_cast<lammpsplugin_factory2*>(&make_wall);
  reg(&p, lmp);

  p.name = "dembreak/feed";
  p.info = "particles fed at a mass rate from a size distribution (dembreak)";
  p.creator.v2 = reinterpret_cast<lammpsplugin_factory2*>(&make_feed);
  reg(&p, lmp);

  p.name = "dembreak/discharge";
  p.info = "a region whose particles leave as product, and the mass ledger (dembreak)";
  p.creator.v2 = reinterpret_cast<lammpsplugin_factory2*>(&make_discharge);
  reg(&p, lmp);
}
