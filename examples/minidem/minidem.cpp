// minidem: the reference DEM engine of dembreak (issue 5, DESIGN "The reference mini-DEM").
//
//   minidem run SCENARIO.json --out DIR [--threads N] [--seed S] [--set /json/pointer=VALUE]...
//
// Exit status 0; 2 on bad input (the command line, a scenario, material or data file), a failed
// write or a run that blows up (its energy balance, checked at each snapshot or every 1000 steps).
//
// Writes DIR/particles_<step>.csv and .vtk snapshots (the first, every output.every steps, and the
// last), DIR/summary.json, with breakage DIR/breakages.csv, DIR/damages.csv and DIR/fines.csv
// (the fines bank), with "cycles" DIR/cycles.csv (originals broken after each impact), with
// output.history DIR/history.csv (particles, broken, forces on and travel of bodies), with walls
// DIR/walls.csv (force, torque and power of each plane and mesh at each snapshot), with a feed
// DIR/feed.csv (each particle fed), with a discharge DIR/product.csv (each particle that left as
// product, discharge.hpp) and the flow keys of summary.json; optionally
// DIR/final.data (LAMMPS data, atom_style sphere). A progress line goes to stderr.
#include "discharge.hpp"
#include "feed.hpp"
#include "lammps_data.hpp"
#include "output.hpp"
#include "scenario.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

namespace {

int run(const std::string& file, const std::filesystem::path& out, int threads,
        std::optional<std::uint64_t> seed, const std::vector<std::string>& sets) {
  using clock = std::chrono::steady_clock;
  auto s = minidem::scenario::read(file, sets);
  if (threads > 0)
    s.engine.threads = threads;
  if (seed)
    s.model.seed = *seed;
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (!std::filesystem::is_directory(out))
    throw std::invalid_argument("--out " + out.string() + " is not a directory that can be made" +
                                (ec ? " (" + ec.message() + ")" : ""));
  { // The scenario as run (after --set), material files by absolute path, for post-processing.
    auto j = minidem::scenario::load(file, sets);
    for (auto& m : j["materials"])
      m["file"] = std::filesystem::absolute(std::filesystem::path(file).parent_path() /
                                            m["file"].get<std::string>())
                      .lexically_normal()
                      .string();
    minidem::output::write_text((out / "scenario.json").string(), j.dump(2) + '\n');
  }
  auto eng = minidem::scenario::build(s);
  const std::size_t start_count = eng.store().count();
  const std::size_t steps =
      s.duration ? std::size_t(std::ceil(*s.duration / eng.time_step())) : s.steps;

  std::ofstream walls;
  if (minidem::output::has_walls(eng)) {
    walls = minidem::output::open((out / "walls.csv").string());
    minidem::output::write_walls_header(walls);
  }
  const auto snapshot = [&] {
    if (walls.is_open())
      minidem::output::write_walls_rows(walls, eng);
    if (s.output.csv)
      minidem::output::write_csv(minidem::output::numbered(out, "particles", eng.steps(), "csv"),
                                 eng.store());
    if (s.output.vtk)
      minidem::output::write_vtk(minidem::output::numbered(out, "particles", eng.steps(), "vtk"),
                                 eng.store(), eng.time());
  };
  snapshot();

  // Repeated impacts (SPEC §12 IV.2): the original particles and how they started.
  std::vector<std::pair<std::size_t, minidem::particle_init>> originals;
  for (std::size_t k = 0; k < s.particles.size(); ++k)
    originals.emplace_back(k, s.particles[k]); // build() gave them ids 0..n−1 in this order
  std::ofstream cycles;
  if (s.cycles > 0) {
    cycles = minidem::output::open((out / "cycles.csv").string());
    cycles << "cycle,time,broken,total\n";
  }
  std::ofstream history;
  if (s.output.history > 0) {
    history = minidem::output::open((out / "history.csv").string());
    minidem::output::write_history_header(history, eng);
  }
  std::size_t cycle = 0;
  const auto end_cycle = [&] {
    eng.break_pending(); // those queued in the cycle's last step
    std::size_t intact = 0;
    for (const auto& [id, init] : originals)
      intact += eng.store().alive[id] && eng.store().state[id].uid == id + 1 ? 1 : 0;
    cycles << ++cycle << ',' << eng.time() << ',' << originals.size() - intact << ','
           << originals.size() << '\n';
    const auto& p = eng.store();
    for (std::size_t k = 0; k < p.slots(); ++k)
      if (p.alive[k] && !p.state[k].pending && p.state[k].uid > originals.size())
        eng.remove_particle(k); // a fragment
    for (const auto& [id, init] : originals)
      if (p.alive[id] && p.state[id].uid == id + 1)
        eng.relocate(id, init.position, init.velocity, init.angular_velocity);
  };

  // Feed and discharge (feed.hpp, discharge.hpp), between steps.
  std::optional<minidem::feed> feed;
  std::optional<minidem::discharge> discharge;
  std::ofstream fed, product;
  minidem::flow_window window;
  if (s.feed) {
    feed.emplace(*s.feed, *s.materials[s.feed->material].density);
    fed = minidem::output::open((out / "feed.csv").string());
    minidem::feed::write_header(fed);
    feed->insert(eng, std::cerr, &fed);
  }
  if (s.discharge) {
    discharge.emplace(*s.discharge);
    product = minidem::output::open((out / "product.csv").string());
    minidem::discharge::write_header(product);
    minidem::mark_window(window, eng, *discharge);
  }
  const auto flow = [&] {
    if (discharge) {
      discharge->remove(eng, product);
      minidem::mark_window(window, eng, *discharge);
    }
    if (feed)
      feed->insert(eng, std::cerr, &fed);
  };

  eng.run(s.warmup); // untimed (benchmarks)
  const auto t0 = clock::now();
  auto last = t0;
  std::size_t particle_steps = 0, last_step = eng.steps();
  const bool tty = isatty(2) != 0;
  // The energy balance is checked at each snapshot, or every 1000 steps without (and at the end).
  const std::size_t check_every =
      s.output.every > 0 ? std::min<std::size_t>(s.output.every, 1000) : 1000;
  for (std::size_t k = 0; (s.duration ? eng.time() < *s.duration : k < steps); ++k) {
    particle_steps += eng.store().count();
    eng.step();
    flow();
    if (eng.steps() % check_every == 0)
      eng.check_energy();
    if (s.cycles > 0 && eng.time() >= double(cycle + 1) * s.cycle_period)
      end_cycle();
    if (s.output.every > 0 && eng.steps() % s.output.every == 0)
      snapshot();
    if (s.output.history > 0 && eng.steps() % s.output.history == 0)
      minidem::output::write_history_row(history, eng);
    const auto now = clock::now();
    if (now - last > std::chrono::seconds(1)) {
      const double dt = std::chrono::duration<double>(now - last).count();
      const double rate = double(eng.steps() - last_step) / dt;
      const double left =
          s.duration ? (*s.duration - eng.time()) / eng.time_step() : double(steps - k - 1);
      std::fprintf(stderr, "%sstep %zu  %.0f steps/s  %zu particles  %zu broken  ETA %.0f s%s",
                   tty ? "\r" : "", eng.steps(), rate, eng.store().count(), eng.broken(),
                   rate > 0 ? left / rate : 0.0, tty ? "   " : "\n");
      last = now;
      last_step = eng.steps();
    }
  }
  const double wall = std::chrono::duration<double>(clock::now() - t0).count();
  eng.check_energy();
  if (tty)
    std::fprintf(stderr, "\n");
  if (eng.steps() > 0 && (s.output.every == 0 || eng.steps() % s.output.every != 0))
    snapshot();
  if (s.output.lammps) {
    std::vector<double> densities;
    for (const auto& m : eng.materials())
      densities.push_back(m.density);
    minidem::lammps_data::write(out / "final.data", eng.store(), int(eng.materials().size()),
                                s.box_lo, s.box_hi, densities);
  }
  if (cycles.is_open())
    minidem::output::close(cycles, (out / "cycles.csv").string());
  if (history.is_open())
    minidem::output::close(history, (out / "history.csv").string());
  if (const auto* m = eng.model()) {
    const auto breakages = (out / "breakages.csv").string(),
               damages = (out / "damages.csv").string();
    auto b = minidem::output::open(breakages), d = minidem::output::open(damages);
    m->log().write_breakages_csv(b);
    m->log().write_damages_csv(d);
    minidem::output::close(b, breakages);
    minidem::output::close(d, damages);
    minidem::output::write_fines_csv((out / "fines.csv").string(), m->fines(), eng.materials());
  }
  auto summary = minidem::output::summary(eng, start_count, wall, particle_steps);
  if (feed) {
    minidem::output::close(fed, (out / "feed.csv").string());
    summary["feed"] = {{"mass", feed->mass()},
                       {"particles", feed->count()},
                       {"waiting_steps", feed->waiting_steps()}};
  }
  if (discharge) {
    minidem::output::close(product, (out / "product.csv").string());
    minidem::add_flow_summary(summary, eng, *discharge, window);
  }
  if (const auto* m = eng.model()) {
    std::size_t impact = 0, compression = 0;
    for (const auto& b : m->log().breakages)
      (b.rule == dembreak::breakage_rule::impact ? impact : compression) += 1;
    summary["breakages_by_rule"] = {{"impact", impact}, {"compression", compression}};
  }
  minidem::output::write_text((out / "summary.json").string(), summary.dump(2) + '\n');
  std::cout << summary.dump() << '\n' << std::flush;
  if (!std::cout)
    throw std::runtime_error("writing the summary to stdout failed");
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app("minidem: the reference DEM engine of dembreak");
  app.require_subcommand(1);
  auto* cmd = app.add_subcommand("run", "run a scenario");
  std::string scenario_file, out_dir;
  int threads = 0;
  std::uint64_t seed = 0;
  cmd->add_option("scenario", scenario_file, "scenario file (JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", out_dir, "output directory")->required();
  cmd->add_option("--threads", threads, "threads of the force loop (default: the scenario's, 1)")
      ->check(CLI::Range(1, 1024));
  auto* seed_opt = cmd->add_option_function<std::string>(
                          "--seed",
                          [&seed](const std::string& text) {
                            try {
                              seed = dembreak::io::parse_seed(text, "--seed");
                            } catch (const dembreak::invalid_parameter& e) {
                              throw CLI::ValidationError(e.what());
                            }
                          },
                          "seed of the breakage model (0 to 2^64 - 1)")
                       ->type_name("UINT64");
  std::vector<std::string> sets;
  cmd->add_option("--set", sets,
                  "replace a scenario value first: /json/pointer=VALUE (JSON), e.g. "
                  "/particles/0/counts=[50,40,1]");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) { // every command-line error exits 2
    std::cerr << "minidem: " << e.what() << '\n';
    return 2;
  }
  try {
    return run(scenario_file, out_dir, threads,
               seed_opt->count() ? std::optional<std::uint64_t>(seed) : std::nullopt, sets);
  } catch (const std::exception& e) {
    const std::string message = e.what();
    std::cerr << (message.rfind("minidem: ", 0) == 0 ? "" : "minidem: ") << message << '\n';
    return 2;
  }
}
