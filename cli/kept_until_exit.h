// An object a command keeps until the process ends and never destroys: freeing a loaded T'
// (its task's many names and small arrays) at exit costs more than a repair's answer. A
// static pointer keeps it reachable, so leak checkers do not count it.
#pragma once

#include <utility>

namespace mars::cli {

template <typename T, typename... Args>
T& make_kept_until_exit(Args&&... args) {
  static T* kept = nullptr;
  delete kept;  // a second command in one process frees the first one's
  kept = new T(std::forward<Args>(args)...);
  return *kept;
}

}  // namespace mars::cli
