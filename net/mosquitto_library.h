// libmosquitto wants mosquitto_lib_init() once before any client and mosquitto_lib_cleanup()
// once at the end (LeakSanitizer reports what it allocates otherwise).
#pragma once

namespace mars::net {

// Initialises libmosquitto on the first call; it is cleaned up when the process exits.
void use_mosquitto_library();

}  // namespace mars::net
