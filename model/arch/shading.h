// The shading and compositing stage (paper section 4.5): at the end of each ray-array row a
// 3x3x3 window of warped voxels around each intersection gives the sample's density
// (bilinear in the row's x-z plane, from the fractional parts) and its gradient (central
// differences at the window centre); a Lambert headlight shades it, and the screen buffer
// composites it into its pixel: surface, composite or mip (stimuli/render_params.h).
#pragma once

#include <cstdint>

#include "model/arch/dsp_initialiser.h"
#include "model/arch/warp_array.h"
#include "stimuli/render_params.h"

namespace vr {

// Per-frame tables of the shading pipeline.
struct ShadingTables {
  Mode mode = Mode::Surface;
  int threshold = 128;
  int opacityBits = 12, shadeBits = 12, accumBits = 16;
  uint32_t opacity[257] = {};  // TF opacity of each whole density (Q0.opacityBits), [256] = [255]
  bool gradientWeighted = false;
  float gradRef = 32.0f;
  float ambient = 0.15f, diffuse = 0.85f;
  uint32_t opaqueLimit = 0;  // a pixel whose opacity reaches this takes no more samples
};

ShadingTables makeShadingTables(const RenderParams& p, const ResolvedFormats& f);

// Sample densities carry 8 fraction bits (Q8.8), so that a threshold or the transfer
// function sees the interpolated value, not a rounded one.
constexpr int kDensityFracBits = 8;

// The sample's density (Q8.8): bilinear in (x, z) from the fractional parts fx, fz (units
// of 2^-fracBits, in [-1/2, 1/2)), rounded to kDensityFracBits.
int sampleDensity(const WarpedVolume& w, int x, int row, int z, int fx, int fz, int fracBits);

// The transfer function's opacity at a Q8.8 density: the table interpolated linearly, which
// is exact for the piecewise-linear ramp when its knots are whole densities.
inline uint32_t opacityAt(const ShadingTables& t, int density) {
  const int i = density >> kDensityFracBits, f = density & ((1 << kDensityFracBits) - 1);
  const int64_t a = t.opacity[i], b = t.opacity[i + 1];
  return uint32_t(a + (((b - a) * f + (1 << (kDensityFracBits - 1))) >> kDensityFracBits));
}

// The sample's shade (Q0.shadeBits) and gradient magnitude (density units per voxel) from
// the central differences of the window centred at (x, row, z).
void sampleShade(const WarpedVolume& w, const FrameSetup& fs, const ShadingTables& t, int x,
                 int row, int z, int fx, int fz, uint32_t& shade, float& gradMag);

// The 3x3x3 window of warped voxels around a sample's voxel, v[dz][dy][dx] with the centre at
// v[1][1][1]: planes z-1, z, z+1 (the stream's V_c, V_b, V_a), rows row-1..row+1 (the
// neighbouring ray-array rows), columns x-1..x+1 (the stream's neighbours). 0 outside.
// With vyfrac, f[dz][dy] is V_f of the window's rows in its planes (warpFraction: the same
// for the three columns of a plane row, so the centre column's); unused without.
struct ShadingWindow {
  uint8_t v[3][3][3] = {};
  uint8_t f[3][3] = {};
};

// The same window read from a warped volume.
ShadingWindow windowAt(const WarpedVolume& w, int x, int row, int z);

// sampleDensity and sampleShade from the window alone: what the clocked shading pipeline
// computes (bit-identical to the warped-volume forms).
int windowDensity(const ShadingWindow& win, int fx, int fz, int fracBits);
// vyfrac: the density interpolated across rows too (trilinear): in each plane the sample's
// row lies between the voxel of its row and the one beyond it, each at its V_f offset.
int windowDensityRows(const ShadingWindow& win, int fx, int fz, const ResolvedFormats& fmt);
// The density as the formats say: windowDensity, or windowDensityRows with vyfrac.
inline int windowDensityFor(const ShadingWindow& win, int fx, int fz, const ResolvedFormats& fmt) {
  return fmt.has(kAccuracyVyFrac) ? windowDensityRows(win, fx, fz, fmt)
                                  : windowDensity(win, fx, fz, fmt.rayFracBits);
}
void windowShade(const ShadingWindow& win, const FrameSetup& fs, const ShadingTables& t, int fx,
                 int fz, uint32_t& shade, float& gradMag);

// A screen-buffer pixel being composited.
struct PixelAccum {
  uint32_t c = 0, a = 0;  // colour and opacity, Q0.accumBits
  uint8_t maxDensity = 0;
  bool done = false;  // surface: hit; composite: opaque
};

// Fold one sample into its pixel (px.done says when it needs no more). density is Q8.8.
void compositeSample(const ShadingTables& t, PixelAccum& px, int density, uint32_t shade,
                     float gradMag);

// Whether a sample of this density can change its pixel's colour: only those are shaded.
inline bool needsShade(const ShadingTables& t, int density) {
  if (t.mode == Mode::Surface) return density >= t.threshold << kDensityFracBits;
  if (t.mode == Mode::Composite) return opacityAt(t, density) > 0;
  return false;
}

// One sample through a rendering pipeline, as arch and the clocked pipelines both run it:
// shade it if the mode can use it (shadeAt(shade, gradMag) computes the shade from what the
// caller holds: the warped volume or the window), then composite. Returns whether it was
// shaded.
template <class ShadeAt>
inline bool shadeAndComposite(const ShadingTables& t, PixelAccum& px, int density,
                              ShadeAt&& shadeAt) {
  uint32_t shade = 0;
  float gradMag = 0;
  const bool shaded = needsShade(t, density);
  if (shaded) shadeAt(shade, gradMag);
  compositeSample(t, px, density, shade, gradMag);
  return shaded;
}

// The pixel's 8-bit value.
uint8_t pixelValue(const ShadingTables& t, const PixelAccum& px);

}  // namespace vr
