// Synthetic volumes with known answers: balls, boxes and the 3D Shepp-Logan head.
//
// Every phantom is sampled at the voxel centres (voxel (i, j, k) at world point (i, j, k)) and
// rounded to the nearest 8-bit value. Surfaces carry a linear ramp `edge` voxels wide, so the
// iso-surface at value/2 lies exactly on the geometric surface and the gradient is defined.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "stimuli/volume.h"

namespace vr::phantom {

// A ball centred at (cx, cy, cz), world (voxel) units.
struct Ball {
  double cx, cy, cz, radius;
  uint8_t value;
};

// Balls in an nx*ny*nz volume, the max of overlapping balls. edge = width in voxels of a linear
// ramp across each surface (density = value * clamp(0.5 + (radius - dist)/edge, 0, 1)), so the
// iso-surface at value/2 lies at dist = radius; edge = 0 gives a binary ball (dist <= radius).
// Throws InputError for a dimension outside 1..8192, more than 2^31 voxels, a non-finite
// centre, a radius outside (0, 1e6], or an edge that is negative or not finite.
Volume balls(int nx, int ny, int nz, const std::vector<Ball>& balls, double edge = 1.0);

// The paper's Figure 7a, "a 40^3 volume of several spheres": five balls of different radii
// (0.10 .. 0.22 of n-1) and values (160 .. 255), laid out in the cube [0, n-1]^3 and fully
// inside it with their edge ramp (for edge <= 1). Throws InputError for n outside 8..8192.
std::vector<Ball> paperSpheres(int n);

// An axis-aligned box [lo, hi] (world units), the same ramp rule per face: density = value *
// clamp(0.5 + s/edge, 0, 1), s = min over the six faces of the signed distance inside that face.
// edge = 0 gives a binary box (lo <= p <= hi on every axis). Throws InputError for bad dims,
// non-finite corners, lo > hi on an axis, or a bad edge.
Volume box(int nx, int ny, int nz, std::array<double, 3> lo, std::array<double, 3> hi,
           uint8_t value, double edge = 1.0);

// The 3D Shepp-Logan head: Kak and Slaney's ten ellipsoids (Principles of Computerized
// Tomographic Imaging, 1988, p. 102) with the higher-contrast densities of Yu, Ye and Wang
// (2004): skull 1.0, brain 0.2, ventricles 0.0, small features 0.3 .. 0.6. The phantom's cube
// [-1, 1]^3 spans the volume's extent [-0.5, n-0.5] on each axis (anisotropic volumes stretch
// it); phantom x, y, z map to volume i, j, k. Density d maps to round(255 clamp(d, 0, 1)).
// Throws InputError for bad dims.
Volume sheppLogan(int nx, int ny, int nz);

}  // namespace vr::phantom
