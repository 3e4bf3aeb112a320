// The simulator's shortcuts: work the engines skip because it cannot change any output
// (images, counters, cycle counts). On by default; VRSIM_NO_SHORTCUTS=1 in the environment
// turns every one off, so a test can render both ways and compare byte for byte
// (docs/architecture.md, "The simulator's shortcuts").
#pragma once

#include <cstdlib>
#include <cstring>

namespace vr {

inline bool& shortcutsFlag() {
  static bool on = [] {
    const char* v = std::getenv("VRSIM_NO_SHORTCUTS");
    return !(v && *v && std::strcmp(v, "0") != 0);
  }();
  return on;
}
inline bool simulatorShortcuts() { return shortcutsFlag(); }
// For tests in one process: set before the engine runs.
inline void setSimulatorShortcuts(bool on) { shortcutsFlag() = on; }

}  // namespace vr
