// The upright screen after the arrays (project issue 14): the screen buffer's address
// generator, which reads the arrays' image turned by a quarter turn (swapped and inverted
// addresses, no arithmetic), and the final 2D warp, which turns the image by the remaining
// angle (at most 45 degrees) with bilinear resampling, as shear-warp's final warp does. Fixed
// point throughout; the SystemC module (model/machine/final_warp.h) runs the same step.
#pragma once

#include <cstdint>
#include <vector>

#include "model/arch/formats.h"
#include "model/arch/view.h"

namespace vr {

// The pixel of the arrays' image that output pixel (col, row) of an image turned by
// quarterTurns x 90 degrees counter-clockwise (its camera's up turned so) reads. Square
// images only (a quarter turn of a W x H image is H x W).
struct PixelAddress {
  int col = 0, row = 0;
};
inline PixelAddress quarterSource(int quarterTurns, int side, int col, int row) {
  switch (quarterTurns & 3) {
    case 1:
      return {row, side - 1 - col};
    case 2:
      return {side - 1 - col, side - 1 - row};
    case 3:
      return {side - 1 - row, col};
    default:
      return {col, row};
  }
}

// The screen buffer's read: the arrays' 8-bit image (row-major, side x side), through the
// address generator (and the columns mirrored when `mirror`: never, every swap is proper).
void screenRead(const uint8_t* arrays, int side, int quarterTurns, bool mirror, uint8_t* out);

// The final warp's registers, as the DSP loads them for a frame. A source position is a
// signed fixed-point (column, row) of the screen buffer's image with fracBits fraction bits
// in a register of coordBits bits (sign included). Output pixel (c, r) samples
//   start + c * colStep + r * rowStep
// which the warp's DDA accumulates (an adder per axis along the row, another per axis down
// the rows): colStep = (C, -S), rowStep = (S, C), C = round(cos a 2^F), S = round(sin a 2^F).
// The bilinear weights are the position's top weightBits fraction bits (truncated).
struct FinalWarpSetup {
  int side = 0;
  int fracBits = 16, weightBits = 8, coordBits = 0;
  double angle = 0;  // radians, the remaining turn the warp applies (|.| <= pi/4)
  int64_t cosQ = 0, sinQ = 0;
  int64_t startCol = 0, startRow = 0;  // output pixel (0, 0)
  // The angle the quantised (C, S) turns by: atan2(S, C).
  double realisedAngle() const;
};

// The set-up for an image side x side turned by `angle` (radians, counter-clockwise on the
// screen, |angle| <= pi/4), at the formats' warp2d bits. Throws InputError where the
// registers cannot hold the size.
FinalWarpSetup setupFinalWarp(double angle, int side, const Formats& formats);

// One output pixel: the bilinear sample of src (side x side, 8-bit, zero outside) at the
// fixed-point position (col, row). The hardware's arithmetic, bit for bit:
//   top = (p00 << W) + fx (p10 - p00),  bottom = (p01 << W) + fx (p11 - p01)
//   value = ((top << W) + fy (bottom - top) + 2^(2W-1)) >> 2W
// p: 8 bits, differences 9 bits signed, top/bottom 8 + W bits, value 8 + 2W bits.
inline uint8_t finalWarpPixel(const FinalWarpSetup& s, const uint8_t* src, int64_t col,
                              int64_t row) {
  const int F = s.fracBits, W = s.weightBits;
  const int64_t ci = col >> F, ri = row >> F;  // arithmetic shifts: floor
  const int fx = int((col & ((int64_t(1) << F) - 1)) >> (F - W));
  const int fy = int((row & ((int64_t(1) << F) - 1)) >> (F - W));
  auto at = [&](int64_t c, int64_t r) -> int {
    return c >= 0 && r >= 0 && c < s.side && r < s.side ? src[r * s.side + c] : 0;
  };
  const int p00 = at(ci, ri), p10 = at(ci + 1, ri), p01 = at(ci, ri + 1), p11 = at(ci + 1, ri + 1);
  const int64_t top = (int64_t(p00) << W) + int64_t(fx) * (p10 - p00);
  const int64_t bottom = (int64_t(p01) << W) + int64_t(fx) * (p11 - p01);
  const int64_t value = (top << W) + int64_t(fy) * (bottom - top) + (int64_t(1) << (2 * W - 1));
  return uint8_t(value >> (2 * W));
}

// The whole warp (the arch engine's): dst[r * side + c] for every output pixel.
void finalWarp(const FinalWarpSetup& s, const uint8_t* src, uint8_t* dst);

// Clocks of the warp stage for one frame: side^2 / pixelsPerClock (rounded up) plus the
// pipeline's latency.
constexpr int kFinalWarpLatency = 4;  // address, fetch, horizontal lerp, vertical lerp
uint64_t finalWarpClocks(int side, int pixelsPerClock);

// An upright view (up not native) needs a square image; the warp, registers that hold it.
// Throws InputError; nothing for a native view.
void checkUpright(const ViewDecomposition& view, int width, int height, const Formats& formats);

// The screen an upright view shows: the arrays' 8-bit image through the address generator's
// quarter turn and, with the warp, the final 2D warp by view.warpAngle.
std::vector<uint8_t> uprightImage(const ViewDecomposition& view, const std::vector<uint8_t>& arrays,
                                  int width, int height, const Formats& formats);

}  // namespace vr
