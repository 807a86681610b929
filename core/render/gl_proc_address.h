#pragma once
// MuJoCo 2.2.2 finds OpenGL functions through the first of eglGetProcAddress, ... that the
// process has loaded. Qt Gui links libEGL, so in the GUI and the CLI MuJoCo would ask EGL —
// which has no current context while OSMesa renders — and fail ("gladLoadGL error"). This unit
// defines eglGetProcAddress in the executable (exported, so it interposes libEGL's): while an
// OSMesa context is current it answers with OSMesaGetProcAddress, otherwise it forwards to the
// real libEGL, so Qt's own EGL use is unaffected.

namespace exo {

/// Referenced by OffscreenRenderer so that the interposer is linked into every executable that
/// renders. Does nothing at run time.
void LinkOsMesaProcAddressInterposer();

}  // namespace exo
