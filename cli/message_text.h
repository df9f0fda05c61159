// The readable log of the execution architecture's messages on stderr (`mars simulate`,
// `mars agent`): one line per message a user cares about.
#pragma once

#include <string>

#include "reactive/transport/messages.h"

namespace mars::cli {

// Empty for the protocol's bookkeeping (ticks, sensing, the end of each tick).
std::string readable_message(const reactive::Message& message);

}  // namespace mars::cli
