#include "core/render/gl_proc_address.h"

#include <dlfcn.h>

#include <GL/osmesa.h>

namespace exo {
void LinkOsMesaProcAddressInterposer() {}
}  // namespace exo

extern "C" {

using ExoGlProc = void (*)();

__attribute__((visibility("default"))) ExoGlProc eglGetProcAddress(const char* name) {
  if (OSMesaGetCurrentContext() != nullptr) {
    return reinterpret_cast<ExoGlProc>(OSMesaGetProcAddress(name));
  }
  using Real = ExoGlProc (*)(const char*);
  static const Real real = reinterpret_cast<Real>(dlsym(RTLD_NEXT, "eglGetProcAddress"));
  return real != nullptr ? real(name) : nullptr;
}

}  // extern "C"
