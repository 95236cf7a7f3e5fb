// minidem: the reference DEM engine of dembreak (issue 5, DESIGN "The reference mini-DEM").
//
//   minidem run SCENARIO.json --out DIR [--threads N] [--seed S] [--set /json/pointer=VALUE]...
//   minidem resume DIR/checkpoint --out DIR2 [--threads N]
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
// product, discharge.hpp) and the flow keys of summary.json; optionally DIR/final.data (LAMMPS
// data, atom_style sphere); with output.checkpoint DIR/checkpoint (checkpoint.hpp), from which
// `resume` continues the run into DIR2 with the same results: the files written as the run goes
// are DIR's cut at the checkpoint, continued. The event log is appended to breakages.csv and
// damages.csv at each energy check and checkpoint. A progress line goes to stderr.
#include "checkpoint.hpp"
#include "discharge.hpp"
#include "feed.hpp"
#include "lammps_data.hpp"
#include "output.hpp"
#include "scenario.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;

/// Makes directory `out`, or throws naming it.
void make_directory(const fs::path& out) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (!fs::is_directory(out))
    throw std::invalid_argument("--out " + out.string() + " is not a directory that can be made" +
                                (ec ? " (" + ec.message() + ")" : ""));
}

/// A file the run appends to as it goes (walls.csv, history.csv, breakages.csv, ...).
struct stream {
  std::string name;
  std::ofstream out;
};

/// The first `length` bytes of checkpoint directory `from`'s file `name` into `out`'s (cut in
/// place when they are the same file): the streamed files as they were at the checkpoint.
void restore_file(const fs::path& from, const fs::path& out, const std::string& name,
                  std::uint64_t length) {
  const auto src = from / name, dst = out / name;
  std::error_code ec;
  const auto size = fs::file_size(src, ec);
  if (ec || size < length)
    throw dembreak::parse_error(src.string() + ": " +
                                (ec ? "cannot be read (" + ec.message() + ")"
                                    : "is " + std::to_string(size) + " bytes, the checkpoint " +
                                          "needs its first " + std::to_string(length)) +
                                ", so the run cannot resume");
  if (fs::exists(dst) && fs::equivalent(src, dst)) {
    fs::resize_file(dst, length);
    return;
  }
  std::ifstream in(src, std::ios::binary);
  std::ofstream o(dst, std::ios::binary | std::ios::trunc);
  std::vector<char> buffer(1 << 16);
  for (std::uint64_t left = length; left > 0 && in && o;) {
    const auto n = std::streamsize(std::min<std::uint64_t>(left, buffer.size()));
    in.read(buffer.data(), n);
    o.write(buffer.data(), in.gcount());
    left -= std::uint64_t(in.gcount());
  }
  o.close();
  if (!in || !o)
    throw std::runtime_error("minidem: copying " + src.string() + " to " + dst.string() +
                             " failed");
}

/// Runs the scenario of `run` into `out`: from its start, or from checkpoint `from` (read
/// from directory `from_dir`, whose streamed files it continues).
int execute(minidem::run_state& run, const fs::path& out,
            const dembreak::io::checkpoint::file* from, const fs::path& from_dir) {
  using clock = std::chrono::steady_clock;
  const auto json = nlohmann::json::parse(run.scenario);
  auto s = minidem::scenario::from_json(run.scenario_file, json);
  if (run.threads > 0)
    s.engine.threads = int(run.threads);
  if (run.has_seed)
    s.model.seed = run.seed;
  make_directory(out);
  { // The scenario as run (after --set), material files by absolute path, for post-processing.
    auto j = json;
    for (auto& m : j["materials"])
      m["file"] =
          fs::absolute(fs::path(run.scenario_file).parent_path() / m["file"].get<std::string>())
              .lexically_normal()
              .string();
    minidem::output::write_text((out / "scenario.json").string(), j.dump(2) + '\n');
  }
  auto eng = minidem::scenario::build(s);
  if (from) {
    minidem::checkpoint_access::restore(*from, eng);
  } else {
    run.start_count = eng.store().count();
    run.steps = s.duration ? std::size_t(std::ceil(*s.duration / eng.time_step())) : s.steps;
  }
  const std::size_t steps = run.steps;

  // The files written as the run goes; resumed, cut where the checkpoint was and appended to.
  std::deque<stream> streams; // open() returns references into it
  const auto open = [&](const std::string& name, const auto& header) -> std::ofstream& {
    auto& st = streams.emplace_back(stream{name, {}});
    const auto file = (out / name).string();
    if (!from) {
      st.out = minidem::output::open(file);
      header(st.out);
      return st.out;
    }
    const auto at = std::find_if(run.files.begin(), run.files.end(),
                                 [&](const auto& f) { return f.first == name; });
    if (at == run.files.end())
      throw dembreak::parse_error(from->source() + ": the checkpoint has no length of " + name);
    restore_file(from_dir, out, name, at->second);
    st.out.open(file, std::ios::app);
    if (!st.out)
      throw std::runtime_error("minidem: cannot write " + file);
    st.out.precision(10);
    return st.out;
  };
  std::ofstream* walls = nullptr;
  if (minidem::output::has_walls(eng))
    walls = &open("walls.csv", minidem::output::write_walls_header);
  const auto snapshot = [&] {
    if (walls)
      minidem::output::write_walls_rows(*walls, eng);
    if (s.output.csv)
      minidem::output::write_csv(minidem::output::numbered(out, "particles", eng.steps(), "csv"),
                                 eng.store());
    if (s.output.vtk)
      minidem::output::write_vtk(minidem::output::numbered(out, "particles", eng.steps(), "vtk"),
                                 eng.store(), eng.time());
  };
  if (!from)
    snapshot();

  // Repeated impacts (SPEC §12 IV.2): the original particles and how they started.
  std::vector<std::pair<std::size_t, minidem::particle_init>> originals;
  for (std::size_t k = 0; k < s.particles.size(); ++k)
    originals.emplace_back(k, s.particles[k]); // build() gave them ids 0..n−1 in this order
  std::ofstream* cycles = nullptr;
  if (s.cycles > 0)
    cycles = &open("cycles.csv", [](std::ofstream& o) { o << "cycle,time,broken,total\n"; });
  std::ofstream* history = nullptr;
  if (s.output.history > 0)
    history = &open("history.csv",
                    [&](std::ofstream& o) { minidem::output::write_history_header(o, eng); });
  // The event log, appended as the run goes (the model keeps none of it).
  std::ofstream *breakages = nullptr, *damages = nullptr;
  if (eng.model()) {
    breakages = &open("breakages.csv", dembreak::event_log::write_breakages_header);
    damages = &open("damages.csv", dembreak::event_log::write_damages_header);
  }
  const auto flush = [&] {
    if (breakages) {
      const auto log = eng.take_log();
      for (const auto& b : log.breakages)
        ++(b.rule == dembreak::breakage_rule::impact ? run.impact_breakages
                                                     : run.compression_breakages);
      log.write_breakages_rows(*breakages);
      log.write_damages_rows(*damages);
    }
    for (auto& st : streams)
      if (!st.out.flush())
        throw std::runtime_error("minidem: writing " + (out / st.name).string() +
                                 " failed (disk full?)");
  };
  std::uint64_t& cycle = run.cycle;
  const auto end_cycle = [&] {
    eng.break_pending(); // those queued in the cycle's last step
    std::size_t intact = 0;
    for (const auto& [id, init] : originals)
      intact += eng.store().alive[id] && eng.store().state[id].uid == id + 1 ? 1 : 0;
    *cycles << ++cycle << ',' << eng.time() << ',' << originals.size() - intact << ','
            << originals.size() << '\n';
    const auto& p = eng.store();
    for (std::size_t k = 0; k < p.slots(); ++k)
      if (p.alive[k] && !p.state[k].pending && p.state[k].uid > originals.size())
        eng.remove_particle(k); // a fragment
    for (const auto& [id, init] : originals)
      if (p.alive[id] && p.state[id].uid == id + 1)
        eng.relocate(id, init.position, init.velocity, init.angular_velocity);
  };
  // Feed and discharge (feed.hpp, discharge.hpp), between steps; their state goes into the
  // checkpoint's run state (run.flow).
  std::optional<minidem::feed> feed;
  std::optional<minidem::discharge> discharge;
  std::ofstream *fed = nullptr, *product = nullptr;
  minidem::flow_window window;
  if (s.feed) {
    feed.emplace(*s.feed, *s.materials[s.feed->material].density);
    fed = &open("feed.csv", minidem::feed::write_header);
  }
  if (s.discharge) {
    discharge.emplace(*s.discharge);
    product = &open("product.csv", minidem::discharge::write_header);
  }
  // The fields of all three, for saving and loading alike (checkpoint.hpp's Io).
  const auto flow_state = [&](auto& io) {
    if (feed)
      feed->state_fields(io);
    if (discharge)
      discharge->state_fields(io);
    window.state_fields(io);
  };
  if (from) {
    dembreak::io::checkpoint::reader r(run.flow, from->source() + ": the feed and discharge");
    minidem::checkpoint_io::loader l{r};
    flow_state(l);
    r.finish();
    if (feed)
      feed->replay();
  } else {
    if (feed)
      feed->insert(eng, std::cerr, fed);
    if (discharge)
      minidem::mark_window(window, eng, *discharge);
  }
  const auto save = [&](std::size_t next) {
    flush();
    run.next = next;
    run.files.clear();
    for (const auto& st : streams)
      run.files.emplace_back(st.name, fs::file_size(out / st.name));
    dembreak::io::checkpoint::writer w;
    minidem::checkpoint_io::saver sv{w};
    flow_state(sv);
    run.flow = w.bytes();
    minidem::write_checkpoint(out, eng, run);
  };
  const auto flow = [&] {
    if (discharge) {
      discharge->remove(eng, *product);
      minidem::mark_window(window, eng, *discharge);
    }
    if (feed)
      feed->insert(eng, std::cerr, fed);
  };

  if (!from)
    eng.run(s.warmup); // untimed (benchmarks)
  const auto t0 = clock::now();
  const std::clock_t cpu0 = std::clock();                   // the process's CPU time: all threads
  const std::uint64_t particle_steps0 = run.particle_steps; // before this invocation's steps
  auto last = t0;
  std::size_t last_step = eng.steps();
  const bool tty = isatty(2) != 0;
  // The energy balance is checked (and the event log written out) at each snapshot, or every
  // 1000 steps without (and at the end).
  const std::size_t check_every =
      s.output.every > 0 ? std::min<std::size_t>(s.output.every, 1000) : 1000;
  for (std::size_t k = run.next; (s.duration ? eng.time() < *s.duration : k < steps); ++k) {
    run.particle_steps += eng.store().count();
    eng.step();
    flow();
    if (eng.steps() % check_every == 0) {
      eng.check_energy();
      flush();
    }
    if (s.cycles > 0 && eng.time() >= double(cycle + 1) * s.cycle_period)
      end_cycle();
    if (s.output.every > 0 && eng.steps() % s.output.every == 0)
      snapshot();
    if (s.output.history > 0 && eng.steps() % s.output.history == 0)
      minidem::output::write_history_row(*history, eng);
    if (s.output.checkpoint > 0 && eng.steps() % s.output.checkpoint == 0)
      save(k + 1);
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
  const double cpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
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
  flush();
  for (auto& st : streams)
    minidem::output::close(st.out, (out / st.name).string());
  if (const auto* m = eng.model())
    minidem::output::write_fines_csv((out / "fines.csv").string(), m->fines(), eng.materials());
  auto summary = minidem::output::summary(eng, run.start_count, {wall, cpu},
                                          run.particle_steps - particle_steps0, run.particle_steps);
  if (feed)
    summary["feed"] = {{"mass", feed->mass()},
                       {"particles", feed->count()},
                       {"waiting_steps", feed->waiting_steps()}};
  if (discharge)
    minidem::add_flow_summary(summary, eng, *discharge, window);
  if (eng.model())
    summary["breakages_by_rule"] = {{"impact", run.impact_breakages},
                                    {"compression", run.compression_breakages}};
  minidem::output::write_text((out / "summary.json").string(), summary.dump(2) + '\n');
  std::cout << summary.dump() << '\n' << std::flush;
  if (!std::cout)
    throw std::runtime_error("writing the summary to stdout failed");
  return 0;
}

int run(const std::string& file, const fs::path& out, int threads,
        std::optional<std::uint64_t> seed, const std::vector<std::string>& sets) {
  minidem::run_state run;
  run.scenario_file = fs::absolute(file).lexically_normal().string();
  run.scenario = minidem::scenario::load(file, sets).dump();
  run.threads = std::uint64_t(std::max(threads, 0));
  run.has_seed = seed.has_value();
  run.seed = seed.value_or(0);
  return execute(run, out, nullptr, {});
}

int resume(const fs::path& checkpoint, const fs::path& out, int threads) {
  const auto f = minidem::read_checkpoint(checkpoint);
  auto run = minidem::checkpoint_access::run_of(f);
  if (threads > 0)
    run.threads = std::uint64_t(threads);
  return execute(run, out, &f, checkpoint.parent_path());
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
  auto* again = app.add_subcommand("resume", "continue a run from its checkpoint");
  std::string checkpoint_file, resume_out;
  int resume_threads = 0;
  again->add_option("checkpoint", checkpoint_file, "checkpoint file (DIR/checkpoint)")
      ->required()
      ->check(CLI::ExistingFile);
  again->add_option("--out", resume_out, "output directory (may be the checkpoint's)")->required();
  again->add_option("--threads", resume_threads, "threads of the force loop (default: the run's)")
      ->check(CLI::Range(1, 1024));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) { // every command-line error exits 2
    std::cerr << "minidem: " << e.what() << '\n';
    return 2;
  }
  try {
    if (again->parsed())
      return resume(checkpoint_file, resume_out, resume_threads);
    return run(scenario_file, out_dir, threads,
               seed_opt->count() ? std::optional<std::uint64_t>(seed) : std::nullopt, sets);
  } catch (const std::exception& e) {
    const std::string message = e.what();
    std::cerr << (message.rfind("minidem: ", 0) == 0 ? "" : "minidem: ") << message << '\n';
    return 2;
  }
}
