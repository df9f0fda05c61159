#include "net/mosquitto_library.h"

#include <mosquitto.h>

namespace mars::net {

void use_mosquitto_library() {
  struct Library {
    Library() { mosquitto_lib_init(); }
    ~Library() { mosquitto_lib_cleanup(); }
  };
  static const Library library;  // thread-safe once; destroyed at exit
}

}  // namespace mars::net
