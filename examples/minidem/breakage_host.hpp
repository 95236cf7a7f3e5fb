// The breakage host part of the minidem engine: everything that talks to
// dembreak::breakage_model (SPEC §3, §9–11), the counterpart of examples/embed/embed.cpp in a
// DEM. Members of class engine (engine.hpp), defined here:
//   - enable_breakage makes the model, one dembreak material per engine material;
//   - contact begins and ends go to the model in pair order after each step's force loop
//     (process_events), each end with its dissipated energies, which also go to the engine's
//     totals (end_event);
//   - the engine is the model's ContactCloser (closer): it ends the open contacts of the
//     particles the model names, in the break cascade and on removal;
//   - break_pending hands the queued particles to the model and applies its plan (apply):
//     parents out, fragments in with their parent's origin;
//   - remove_particle ends a particle's contacts through the model (its partners get their
//     energies) before its mass leaves.
// The force loop's parts of the model, in engine.hpp's hot loops: the overlap and sibling shares
// (rebuild, load) and each particle's compression work (finish_block: on_compression, SPEC §10).
#pragma once

#include <dembreak/breakage_model.hpp>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include "engine.hpp"

namespace minidem {

/// The engine as the model's ContactCloser (dembreak/concepts.hpp).
struct engine::closer {
  engine& host;
  bool close(std::span<const std::size_t> ids, dembreak::contact_sink<std::size_t> sink) {
    for (const auto id : ids)
      host.end_contacts_of(id, sink);
    return !ids.empty();
  }
};

/// Switches breakage on: one dembreak material per engine material, in the same order.
/// Call before adding particles.
inline void engine::enable_breakage(std::vector<dembreak::material> m,
                                    const dembreak::model_options& o,
                                    dembreak::mass_balance::selectable balance) {
  if (m.size() != materials_.size())
    throw std::invalid_argument("minidem: one breakage material per material");
  if (particles_.count() > 0)
    throw std::logic_error("minidem: enable_breakage before adding particles");
  model_ = std::make_unique<model_type>(std::move(m), o, balance);
}

/// Removes a particle between steps: its contacts end (its partners get their energies, it
/// is not damaged), its mass is lost.
inline void engine::remove_particle(std::size_t id) {
  if (id >= particles_.slots() || !particles_.alive[id])
    throw std::out_of_range("minidem: removing a particle that does not exist");
  if (particles_.state[id].pending)
    throw std::logic_error("minidem: removing a particle that breaks at the next step");
  if (model_) {
    closer c{*this};
    model_->on_particle_removed(particles_, id, c);
  } else {
    end_contacts_of(id, [](const event&) {}); // the totals only
  }
  removed_mass_ += particles_.mass[id];
  take_back(id);
  particles_.remove(id);
  structure_changed_ = true;
}

/// Replaces the particles queued for breakage by the model's fragments now. Each step does it
/// after its first kick and drift (where a LAMMPS step does, in pre_exchange); call it between
/// steps to count or move particles without the queued ones.
inline void engine::break_pending(double at) {
  if (model_ && model_->pending() > 0) {
    closer c{*this};
    model_->set_time(at);
    apply(model_->break_pending(particles_, c));
  }
}

inline engine::event engine::make_event(const pair_entry& e, const vec3& n) const {
  return {.first = body_of::particle(e.i),
          .second = e.with_body ? body_of::geometry(body_stiffness_[e.j]) : body_of::particle(e.j),
          .normal = n};
}

/// A contact ended: its energies go to the totals and into the event for the model (SPEC §3).
inline engine::event engine::end_event(const pair_entry& e, contact_law::history& h,
                                       const vec3& n) {
  auto ev = make_event(e, n);
  ev.e_norm = std::max(0.0, h.e_norm);
  ev.e_tang = std::max(0.0, h.e_tang);
  ev.overlap = std::max(0.0, h.overlap - h.baseline);
  dissipated_.normal += ev.e_norm;
  dissipated_.tangential += ev.e_tang;
  h.e_norm = h.e_tang = 0.0;
  return ev;
}
inline void engine::report_end(const pair_entry& e, contact_law::history& h, const vec3& n) {
  const auto ev = end_event(e, h, n);
  if (model_)
    model_->on_contact_end(particles_, ev);
}

/// Contact begins and ends in pair order.
inline void engine::process_events() {
  // In thread order, which is block order: the threads' ranges of blocks are contiguous and
  // ascending (balance.hpp), so the events' order does not depend on the split.
  for (const auto& s : scratch_)
    for (const auto& ch : s.changes) {
      const auto& e = list_.pairs[ch.pair];
      if (ch.status == ended)
        report_end(e, list_.history[ch.pair], ch.normal);
      else
        model_->on_contact_begin(particles_, make_event(e, ch.normal));
    }
}

/// Ends every open contact of particle `id`, each given to `report`, and clears its pairs.
template <class Report> void engine::end_contacts_of(std::size_t id, const Report& report) {
  if (id + 1 >= list_.start.size())
    return;
  for (std::uint32_t q = list_.start[id]; q < list_.start[id + 1]; ++q) {
    const std::uint32_t c = list_.incidence[q] >> 1;
    auto& h = list_.history[c];
    if (h.touching())
      report(end_event(list_.pairs[c], h, contact_normal(list_.pairs[c])));
  }
  list_.forget(id);
}

/// The model's plan applied: parents out, fragments in with their parent's origin.
inline void engine::apply(const dembreak::breakage_plan<std::size_t>& plan) {
  origins_.clear();
  for (const auto& f : plan.fragments)
    origins_.push_back(particles_.origin[f.parent]);
  for (const auto id : plan.removals) {
    take_back(id);
    particles_.remove(id);
  }
  for (std::size_t k = 0; k < plan.fragments.size(); ++k) {
    const auto& f = plan.fragments[k];
    const auto id = particles_.insert({.position = f.position,
                                       .velocity = f.velocity,
                                       .angular_velocity = f.angular_velocity,
                                       .radius = 0.5 * f.diameter,
                                       .density = 0.0,
                                       .mass = f.mass,
                                       .material = static_cast<std::uint32_t>(f.material)});
    particles_.state[id] = f.state;
    particles_.origin[id] = origins_[k];
    supply(id);
  }
  broken_ += plan.removals.size();
  structure_changed_ = true;
}

} // namespace minidem
