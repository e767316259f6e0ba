// Mesa's DRI driver, once loaded by EGL or GLX, kept loaded to the end of the process in the ASan
// build (SAN=1). The driver keeps a few blocks from its static data to the end; eglTerminate and
// glfwTerminate unload it, and LeakSanitizer, which checks at exit, then finds those blocks
// referenced from nowhere and cannot name the module they came from. Pinned, the driver's data
// stays mapped and LeakSanitizer sees the blocks referenced, as they are; every allocation of
// the program itself is checked as anywhere else. In every other build this does nothing.
#pragma once

namespace gcmsc::view {

/// Pins every DRI driver loaded so far (RTLD_NOLOAD | RTLD_NODELETE); call after the GL
/// context exists. Does nothing outside the ASan build.
void pinGraphicsDrivers();

}  // namespace gcmsc::view
