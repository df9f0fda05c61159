#include "net/mosquitto_api.h"

#include <dlfcn.h>
#include <fmt/format.h>

#include <cstdlib>
#include <optional>

#include "core/error.h"

namespace mars::net {

namespace {

constexpr const char* kLibrary = "libmosquitto.so.1";

std::string dl_error() {
  const char* e = dlerror();
  return e ? e : "unknown error";
}

UnavailableError cannot_load(const std::string& library, const std::string& why) {
  return UnavailableError(fmt::format(
      "MQTT needs libmosquitto at run time, and {} cannot be loaded: {}. Install it "
      "(Debian, Ubuntu: apt-get install libmosquitto1){}",
      library, why,
      library == kLibrary ? ""
                          : fmt::format(", or unset MARS_LIBMOSQUITTO (it names {})", library)));
}

}  // namespace

std::string mosquitto_library_name() {
  const char* name = std::getenv("MARS_LIBMOSQUITTO");
  return name && *name ? name : kLibrary;
}

MosquittoApi load_mosquitto_api(const std::string& library) {
  // RTLD_NOW: a library whose own dependencies are missing fails here, not at some call.
  void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw cannot_load(library, dl_error());
  MosquittoApi api;
#define MARS_MOSQUITTO_RESOLVE(name)                                                     \
  dlerror();                                                                             \
  api.name = reinterpret_cast<decltype(api.name)>(dlsym(handle, #name));                 \
  if (!api.name) {                                                                       \
    const std::string why = fmt::format("no function {} in it ({})", #name, dl_error()); \
    dlclose(handle);                                                                     \
    throw cannot_load(library, why);                                                     \
  }
  MARS_MOSQUITTO_FUNCTIONS(MARS_MOSQUITTO_RESOLVE)
#undef MARS_MOSQUITTO_RESOLVE
  return api;  // the handle stays open for the rest of the process
}

const MosquittoApi& mosquitto_api() {
  struct Library {
    std::optional<MosquittoApi> api;
    std::string failure;
    Library() {
      try {
        api = load_mosquitto_api(mosquitto_library_name());
      } catch (const UnavailableError& e) {
        failure = e.what();
        return;
      }
      api->mosquitto_lib_init();
    }
    ~Library() {
      if (api) api->mosquitto_lib_cleanup();
    }
  };
  static const Library library;  // thread-safe once; destroyed at exit
  if (!library.api) throw UnavailableError(library.failure);
  return *library.api;
}

}  // namespace mars::net
