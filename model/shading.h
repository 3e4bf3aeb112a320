// The shading and compositing stage (paper section 4.5): at the end of each ray-array row a
// 3x3x3 window of warped voxels around each intersection gives the sample's density
// (bilinear in the row's x-z plane, from the fractional parts) and its gradient (central
// differences at the window centre); a Lambert headlight shades it, and the screen buffer
// composites it into its pixel: surface, composite or mip (stimuli/render_params.h).
#pragma once

#include <cstdint>

#include "model/dsp_initialiser.h"
#include "model/warp_array.h"
#include "stimuli/render_params.h"

namespace vr {

// Per-frame tables of the shading pipeline.
struct ShadingTables {
  Mode mode = Mode::Surface;
  int threshold = 128;
  int opacityBits = 12, shadeBits = 12, accumBits = 16;
  uint32_t opacity[256] = {};  // TF opacity of each density (Q0.opacityBits)
  bool gradientWeighted = false;
  float gradRef = 32.0f;
  float ambient = 0.15f, diffuse = 0.85f;
  uint32_t opaqueLimit = 0;  // a pixel whose opacity reaches this takes no more samples
  // Which window terms a mode needs.
  bool needGradient() const { return mode != Mode::Mip; }
};

ShadingTables makeShadingTables(const RenderParams& p, const ResolvedFormats& f);

// The window's voxels at (x, row, z), 0 outside the warped volume (up to one voxel out).
inline int warpedAt(const WarpedVolume& w, int x, int row, int z) { return w.at(x, row, z); }

// The sample's density: bilinear in (x, z) from the fractional parts fx, fz (units of
// 2^-fracBits, in [-1/2, 1/2)), rounded to 8 bits.
int sampleDensity(const WarpedVolume& w, int x, int row, int z, int fx, int fz, int fracBits);

// The sample's shade (Q0.shadeBits) and gradient magnitude (density units per voxel) from
// the central differences of the window centred at (x, row, z).
void sampleShade(const WarpedVolume& w, const FrameSetup& fs, const ShadingTables& t, int x,
                 int row, int z, int fx, int fz, uint32_t& shade, float& gradMag);

// A screen-buffer pixel being composited.
struct PixelAccum {
  uint32_t c = 0, a = 0;  // colour and opacity, Q0.accumBits
  uint8_t maxDensity = 0;
  bool done = false;  // surface: hit; composite: opaque
};

// Fold one sample into its pixel. Returns false if the pixel needs no more samples.
void compositeSample(const ShadingTables& t, PixelAccum& px, int density, uint32_t shade,
                     float gradMag);

// The pixel's 8-bit value.
uint8_t pixelValue(const ShadingTables& t, const PixelAccum& px);

}  // namespace vr
