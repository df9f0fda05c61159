// The exit codes of every mars command. They follow Fast Downward's driver where the
// meanings overlap, so scripts written around it keep working (see README "Exit codes").
#pragma once

namespace mars {

enum class ExitCode : int {
  Success = 0,
  PlanInvalid = 1,               // `mars validate`: the plan was read and is not valid
  UnsolvableByTranslation = 10,  // proven unsolvable while translating
  UnsolvableBySearch = 11,       // proven unsolvable by an exhaustive search
  Incomplete = 12,               // no answer: a budget was hit, search incomplete
  OutOfMemory = 22,
  OutOfTime = 23,
  OutOfTimeAndMemory = 24,
  BadInput = 31,  // PDDL, SAS+, JSON or a state that does not fit
  InternalError = 32,
  Unsupported = 34,  // a feature mars does not support
  Unavailable = 35,  // a broker or a peer that could not be reached
  BadUsage = 36,     // bad command-line use
  Refused = 37,      // the broker or the team refused this party: credentials, name taken
};

constexpr int to_int(ExitCode code) { return static_cast<int>(code); }

}  // namespace mars
