// The DSP initialiser: once per frame, from the two rotation angles and the sizes, the warp
// rows' start values and increment and each ray's start point and increments, in the
// hardware's fixed-point formats (paper sections 4.3, 4.4, 5.2, 5.4).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "model/arch/formats.h"
#include "model/arch/types.h"
#include "model/arch/view.h"

namespace vr {

struct FrameSetup {
  ResolvedFormats fmt;
  std::array<int, 3> dims{0, 0, 0};  // the volume in the limited frame (Lx, Ly, Lz)
  int width = 0, height = 0;         // the image: ray-array columns x warp rows
  double thetaX = 0, thetaY = 0;     // radians

  // Warp array. Voxel y' of a column enters at row y' + entryOffset. Source row y' has
  // V_y(y', z') = warpStart[y'] + z' * warpInc (warpFracBits, biased by +1/2 so that the
  // integer part is the nearest row), kept by two registers and an adder per row.
  int warpStages = 0;  // n: columns of the warp array
  int entryOffset = 0;
  std::vector<int64_t> warpStart;
  int64_t warpInc = 0;

  // Ray array. Rays of row y, pixel column j: rays[y * width + j]. A step of one voxel
  // spacing adds (rayDx, rayDz) to (R_x, R_z); R_z counts planes (docs: "Ray array").
  int32_t rayDx = 0, rayDz = 0;
  std::vector<RayRegs> rays;
  // The memory reads the columns of each plane in descending x' when rays lean to -x', so
  // that every ray meets its samples in stream order.
  bool columnsDescending = false;

  // Shading: the gradient's frame change (sheared window -> rotated frame) and the view
  // direction, as Q1.14 constants.
  int32_t cosX14 = 0, tanX14 = 0, sinY14 = 0, cosY14 = 0;

  // The values the DSP computes for this frame: one start per source row plus one per ray.
  uint64_t dspOps = 0;

  // Instrumentation for the stability study (docs/stability.md): with keepExact set before
  // initialiseFrame, the exact (double) values the registers were rounded from, in the
  // registers' units (cells, rows; biased as the registers are).
  bool keepExact = false;
  std::vector<double> warpStartExact;  // V_y(y', 0) exactly
  double warpIncExact = 0;             // -sin tX
  double rayDxExact = 0, rayDzExact = 0;
  struct RayExact {
    double x = 0, z = 0;  // the ray's first sample exactly (where rays[] starts)
    int64_t samples = 0;  // lattice samples of the exact ray inside the volume from there on
  };
  std::vector<RayExact> raysExact;
  // Skipping (Formats::skip, model/arch/skip.h): per pass (rowBand x colTiles + colTile) the
  // planes its rays sample, [first, last] (last < first: the pass is skipped); empty: every
  // pass samples every plane. warpBypass: the warp array passes columns straight through.
  // gap (space leaping, empty when there is none): per plane, 1 where a plane inside
  // [first, last] is not sampled (the ray array sends its plane header; docs/architecture.md,
  // "Gaps inside a pass"). The memory streams each sampled plane and the planes beside it.
  struct PassPlanes {
    int first = 0, last = -1;
    std::vector<uint8_t> gap;
    bool sampled(int z) const {
      return z >= first && z <= last && (gap.empty() || !gap[size_t(z)]);
    }
    bool header(int z) const { return !gap.empty() && z >= first && z <= last && gap[size_t(z)]; }
    bool streamed(int z) const { return sampled(z) || sampled(z - 1) || sampled(z + 1); }
    bool hasGaps() const { return !gap.empty(); }
    // Bands of columns (space leaping): per plane the columns [x0, x1] the memory reads;
    // the others it sends as zero columns without an access (empty: every column is read).
    std::vector<int16_t> x0, x1;
    bool reads(int z, int x) const {
      return x0.empty() || (x >= x0[size_t(z)] && x <= x1[size_t(z)]);
    }
  };
  std::vector<PassPlanes> passPlanes;
  bool warpBypass = false;
  // The plane a pass's rays leave at (their R_z limit): the pass's last plane + 1.
  int passOf(int row, int j) const { return (row / fmt.rayRows) * fmt.colTiles + j / fmt.rayWidth; }
  int rayLimitZ(int pass) const {
    return passPlanes.empty() ? dims[2] : passPlanes[size_t(pass)].last + 1;
  }
  // The pass's plan, or nullptr when every plane of it is sampled.
  const PassPlanes* gapsOf(int pass) const {
    return passPlanes.empty() || !passPlanes[size_t(pass)].hasGaps() ? nullptr
                                                                     : &passPlanes[size_t(pass)];
  }
};

// Compute a frame's set-up into fs (its storage reused). Throws InputError when the formats
// cannot hold it.
void initialiseFrame(const ViewDecomposition& view, const std::array<int, 3>& limitedDims,
                     int width, int height, const Formats& formats, FrameSetup& fs);
inline FrameSetup initialiseFrame(const ViewDecomposition& view,
                                  const std::array<int, 3>& limitedDims, int width, int height,
                                  const Formats& formats) {
  FrameSetup fs;
  initialiseFrame(view, limitedDims, width, height, formats, fs);
  return fs;
}

// Cell of a biased fixed-point ray coordinate (its integer part) and its fraction in
// [-1/2, 1/2) cell, in units of 2^-fracBits.
inline int cellOf(int32_t r, int fracBits) { return r >> fracBits; }
inline int fractionOf(int32_t r, int fracBits) {
  return (r & ((1 << fracBits) - 1)) - (1 << (fracBits - 1));
}

}  // namespace vr
