// Every register of a frame against its width (docs/stability.md, "Overflow"): the warp
// rows' V_y accumulators over every plane, each ray's R_x and R_z from its first sample to
// the step that leaves the volume, and the increments. The formats' bounds
// (model/arch/formats.cpp) say this is always 0; the arch engine counts it anyway, so that a
// wrap could never pass silently.
#pragma once

#include <cstdint>

#include "model/arch/dsp_initialiser.h"

namespace vr {

uint64_t countRegisterOverflows(const FrameSetup& fs);

}  // namespace vr
