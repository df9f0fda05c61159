#include "reactive/execution/executor.h"

namespace mars::reactive {

void Executor::act(const std::string& action, long long cost) {
  party_.send(MessageKind::Act, kControlName, ActBody{action, cost});
}

void Executor::on_sensed(const SensedBody& sensed) {
  party_.send(MessageKind::Observation, kMonitorName,
              ObservationBody{sensed.action, std::nullopt, sensed.atoms, std::nullopt});
}

}  // namespace mars::reactive
