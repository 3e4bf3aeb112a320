// One view of the stability study (docs/stability.md): each fixed-point accumulation of
// the arch model against the exact value it was rounded from, and each register against its
// width. Used by the stability tool (tb/stability/stability.cpp) and tests/property_test.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "model/arch/dsp_initialiser.h"
#include "model/arch/formats.h"

namespace vr {

struct ViewResult {
  double theta = 0, phi = 0;
  std::string range;
  double thetaXDeg = 0, thetaYDeg = 0;
  double warpDrift = 0;                // rows: |V_y - exact| over every (y', z')
  long warpRowErrors = 0;              // (y', z') whose target row is not the exact value's
  double rayDriftX = 0;                // cells: |R_x - exact| over every sample of every ray
  double rayDriftZ = 0;                // planes: |R_z - exact|
  double warpBound = 0, rayBound = 0;  // derived bounds of this view (below)
  long overflows = 0;                  // register values outside their widths
  long raysActive = 0, raysNeverFinish = 0;
  long raysShort = 0, raysLong = 0;  // fewer / more samples than the exact ray has inside
  long raysMissed = 0;               // the exact ray meets the volume, the register ray not
  long samplesShort = 0;             // samples the short rays miss at their ends
  uint64_t voxelsDropped = 0, voxelsCropped = 0;
  bool imaged = false;
  double rmse = 0, maxError = 0;
  uint64_t samplesLost = 0;
  std::string error;  // InputError: the formats could not hold the frame
};

// The derived bound of an accumulation of `steps` additions: 2^-(F+1) (1 + steps).
double accumulationBound(int fracBits, int64_t steps);

// Study one view of a volume of worldDims with these formats (fs: reused storage).
ViewResult studyView(const std::array<int, 3>& worldDims, double theta, double phi,
                     const Formats& formats, FrameSetup& fs);

}  // namespace vr
