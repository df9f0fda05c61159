#include "reactive/control/simulation.h"

#include "parser/atom_text.h"

namespace mars::reactive {

Simulation::Simulation(const sas::PddlText& pddl, const std::vector<std::string>& team,
                       const std::vector<ScenarioEvent>& scenario, const RandomFailures& random,
                       ResourceLimits& limits)
    : parsed_(pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file)),
      world_(parsed_.domain, parsed_.problem),
      failures_(pddl, team, scenario, random, limits) {}

void Simulation::begin_tick(int tick, const std::deque<std::string>& upcoming, const Emit& emit) {
  failures_.at_tick(
      tick, [&] { return world_.true_atoms(); }, upcoming,
      [&](const std::string& atom, bool value, const std::string& cause) {
        world_.set_atom(atom, value);
        EventBody event;
        event.atom = atom;
        event.value = value;
        event.cause = cause;
        emit("all", event);
      });
}

void Simulation::apply(int tick, const std::vector<WorldAct>& acts, const Emit& emit) {
  for (const WorldAct& a : acts) {
    if (failures_.no_effect(tick, a.action)) continue;
    std::size_t pos = 0;
    const pddl::AtomText atom = pddl::read_atom(a.action, pos, "action");
    if (const auto refused = world_.apply({atom.name, atom.args, 0, 0}, tick + 1)) {
      EventBody event;
      event.refused = a.action;
      event.why = refused->message;
      emit(a.party, event);
    }
  }
}

}  // namespace mars::reactive
