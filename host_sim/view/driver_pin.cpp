#include "host_sim/view/driver_pin.hpp"

#if defined(__SANITIZE_ADDRESS__)
#include <dlfcn.h>
#include <link.h>

#include <cstring>
#endif

namespace gcmsc::view {

#if defined(__SANITIZE_ADDRESS__)
namespace {

int pinIfDriver(dl_phdr_info* info, std::size_t, void*) {
  const char* path = info->dlpi_name;
  if (path == nullptr ||
      (std::strstr(path, "_dri.so") == nullptr && std::strstr(path, "libgallium") == nullptr))
    return 0;
  // Already loaded: this takes a reference that is never given back and marks it never to be
  // unloaded.
  dlopen(path, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
  return 0;
}

}  // namespace

void pinGraphicsDrivers() {
  dl_iterate_phdr(pinIfDriver, nullptr);
}
#else
void pinGraphicsDrivers() {}
#endif

}  // namespace gcmsc::view
