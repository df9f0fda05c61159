#include "core/progress.h"

namespace mars {
namespace {
Verbosity g_verbosity = Verbosity::Normal;
}

void set_verbosity(Verbosity verbosity) { g_verbosity = verbosity; }
Verbosity verbosity() { return g_verbosity; }

}  // namespace mars
