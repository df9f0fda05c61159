// libmosquitto, loaded at run time: `mars` does not link it, so the commands that use no
// broker (most of them, and most are short) do not pay for loading it and the libssl and
// libcrypto it brings (about 5 ms at every start). The first MQTT client dlopen()s it, once
// per process; <mosquitto.h> still gives the types, the constants and the functions' types
// at compile time (a build dependency: libmosquitto-dev).
#pragma once

#include <mosquitto.h>

#include <string>

namespace mars::net {

// Every libmosquitto function mars calls (net/, tests/net). Adding one here is all it takes
// to call it: the loader resolves each name with dlsym().
#define MARS_MOSQUITTO_FUNCTIONS(X)    \
  X(mosquitto_lib_init)                \
  X(mosquitto_lib_cleanup)             \
  X(mosquitto_new)                     \
  X(mosquitto_destroy)                 \
  X(mosquitto_user_data_set)           \
  X(mosquitto_will_set)                \
  X(mosquitto_tls_set)                 \
  X(mosquitto_username_pw_set)         \
  X(mosquitto_reconnect_delay_set)     \
  X(mosquitto_int_option)              \
  X(mosquitto_connect)                 \
  X(mosquitto_connect_async)           \
  X(mosquitto_disconnect)              \
  X(mosquitto_publish)                 \
  X(mosquitto_subscribe)               \
  X(mosquitto_subscribe_multiple)      \
  X(mosquitto_loop)                    \
  X(mosquitto_loop_start)              \
  X(mosquitto_loop_stop)               \
  X(mosquitto_connect_callback_set)    \
  X(mosquitto_disconnect_callback_set) \
  X(mosquitto_subscribe_callback_set)  \
  X(mosquitto_publish_callback_set)    \
  X(mosquitto_message_callback_set)    \
  X(mosquitto_strerror)                \
  X(mosquitto_connack_string)

// The functions, by their C names: `api.mosquitto_new(...)`.
struct MosquittoApi {
#define MARS_MOSQUITTO_MEMBER(name) decltype(&::name) name = nullptr;
  MARS_MOSQUITTO_FUNCTIONS(MARS_MOSQUITTO_MEMBER)
#undef MARS_MOSQUITTO_MEMBER
};

// The library mars loads: libmosquitto.so.1 (Debian's libmosquitto1), unless the
// environment variable MARS_LIBMOSQUITTO names another file. That variable is for tests
// (a name that does not exist shows the error a machine without the library gives) and for
// a libmosquitto installed elsewhere; it is read once, at the first MQTT client.
std::string mosquitto_library_name();

// libmosquitto, loaded and initialised (mosquitto_lib_init) on the first call, thread-safe
// and once per process; mosquitto_lib_cleanup runs when the process exits. The library
// stays loaded until then (no dlclose: its threads and callbacks may run until the end).
// Throws UnavailableError when it cannot be loaded (see load_mosquitto_api); that answer
// too is given once and kept.
const MosquittoApi& mosquitto_api();

// Loads `library` (dlopen, every symbol resolved now) and resolves every function above,
// without initialising it; each call loads it again (one more reference to the same
// library). Throws UnavailableError naming the library, dlerror() and the package to install
// when the library or one of the functions is missing. UnavailableError (exit 35), not
// UnsupportedError (34): this mars does support MQTT, and the input is fine; the machine
// lacks a run-time library, and the same command works once it is installed.
MosquittoApi load_mosquitto_api(const std::string& library);

}  // namespace mars::net
