// The stability study (docs/stability.md): for every view of a grid, each fixed-point
// accumulation of the arch model (every warp row's V_y over the planes, every ray's R_x and
// R_z over its steps) against the exact value it was rounded from, the registers' ranges
// against their widths, rays that never finish or stop short, the warp array's dropped
// voxels, and (on every K-th view) the image against golden and the samples lost.
//
//   stability --n 64 [--dims X,Y,Z] [--theta-step 1] [--phi-step 1] [--ray-frac-bits 8]
//             [--warp-frac-bits 16] [--image-every 0] [--csv FILE] [--check] [--quiet]
//
// One CSV row a view; a summary (worst views, bounds) as JSON on stdout. With --check the
// exit status is 1 when any register overflows, any ray never finishes, or a drift exceeds
// the bound derived for the format (below).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "model/arch/dsp_initialiser.h"
#include "model/arch/memory.h"
#include "model/arch/pe_types.h"
#include "model/arch/ray_array.h"
#include "model/arch/view.h"
#include "model/arch/warp_array.h"
#include "stimuli/errors.h"
#include "stimuli/phantom_kind.h"
#include "tb/cli/compare.h"

namespace vr {
namespace {

using json = nlohmann::ordered_json;

struct ViewResult {
  double theta = 0, phi = 0;
  std::string range;
  double thetaXDeg = 0, thetaYDeg = 0;
  double warpDrift = 0;     // rows: |V_y - exact| over every (y', z')
  long warpRowErrors = 0;   // (y', z') whose target row is not the exact value's
  double rayDriftX = 0;     // cells: |R_x - exact| over every sample of every ray
  double rayDriftZ = 0;     // planes: |R_z - exact|
  double warpBound = 0, rayBound = 0;  // derived bounds of this view (below)
  long overflows = 0;       // register values outside their widths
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

// The derived bounds. A start is rounded once (at most half a unit, 2^-(F+1)), an increment
// once (at most 2^-(F+1) per step), so after k steps the register is within
// 2^-(F+1) (1 + k) of the exact value; k < planes for V_y, k < the ray's samples for R_x,
// R_z. (The double arithmetic before rounding adds ~1e-13, far below a unit.)
double accumulationBound(int fracBits, int64_t steps) {
  return std::ldexp(1.0, -(fracBits + 1)) * double(1 + std::max<int64_t>(0, steps));
}

ViewResult studyView(const std::array<int, 3>& worldDims, double theta, double phi,
                     const Formats& formats, FrameSetup& fs) {
  ViewResult v;
  v.theta = theta;
  v.phi = phi;
  ViewDecomposition view = decomposeView(theta, phi);
  v.range = view.rangeName;
  v.thetaXDeg = view.thetaX * 180 / M_PI;
  v.thetaYDeg = view.thetaY * 180 / M_PI;
  const std::array<int, 3> dims = view.swap.limitedDims(worldDims);
  const int side = defaultImageSide(std::max({dims[0], dims[1], dims[2]}));
  fs.keepExact = true;
  try {
    initialiseFrame(view, dims, side, side, formats, fs);
  } catch (const InputError& e) {
    v.error = e.what();
    return v;
  }
  const ResolvedFormats& f = fs.fmt;
  const int FW = f.warpFracBits, F = f.rayFracBits;
  const int lx = dims[0], ly = dims[1], lz = dims[2];
  const WarpPeWidths ww = warpPeWidths(f);
  const RayPeWidths rw = rayPeWidths(f);

  // Warp rows: V_y(y', z') = start + z' inc, every plane, against the exact value.
  const double unitW = std::ldexp(1.0, -FW);
  v.warpBound = accumulationBound(FW, lz - 1);
  for (int y = 0; y < ly; ++y) {
    int64_t vy = fs.warpStart[y];
    for (int z = 0; z < lz; ++z, vy += fs.warpInc) {
      const double exact = fs.warpStartExact[y] + z * fs.warpIncExact;
      v.warpDrift = std::max(v.warpDrift, std::abs(double(vy) * unitW - exact));
      v.warpRowErrors += (vy >> FW) != int64_t(std::floor(exact));
      // The accumulator: rowBits + 2 integer bits with the sign, FW of fraction.
      v.overflows += !fitsSigned(vy, ww.vy + FW);
    }
  }
  WarpCounters wc;
  std::vector<int> source(fs.height);
  for (int z = 0; z < lz; ++z) warpPlaneMap(fs, z, source.data(), wc);
  v.voxelsDropped = wc.voxelsDropped * uint64_t(lx);
  v.voxelsCropped = wc.voxelsCropped * uint64_t(lx);

  // Rays: R = start + k inc is linear in k, so its distance from the exact line is largest
  // at the first or the last sample; the registers' extremes are there too (and one step
  // past the last, where the ray leaves).
  const double unitR = std::ldexp(1.0, -F);
  v.overflows += !fitsSigned(fs.rayDx, rw.inc) + !fitsSigned(fs.rayDz, rw.inc);
  if (fs.rayDz <= 0) v.raysNeverFinish = long(fs.rays.size());
  int64_t maxSteps = 0;
  for (size_t i = 0; i < fs.rays.size(); ++i) {
    const RayRegs& r = fs.rays[i];
    const FrameSetup::RayExact& e = fs.raysExact[i];
    if (!r.active) {
      v.raysMissed += e.samples > 0;
      continue;
    }
    ++v.raysActive;
    if (fs.rayDz <= 0) continue;
    const int64_t count = raySampleCount(r, fs.rayDx, fs.rayDz, lx, lz, F);
    maxSteps = std::max(maxSteps, count - 1);
    if (count > e.samples) ++v.raysLong;
    if (count < e.samples) {
      ++v.raysShort;
      v.samplesShort += long(e.samples - count);
    }
    for (int64_t k : {int64_t(0), count - 1}) {
      const double rx = (r.rx + double(k) * fs.rayDx) * unitR;
      const double rz = (r.rz + double(k) * fs.rayDz) * unitR;
      v.rayDriftX = std::max(v.rayDriftX, std::abs(rx - (e.x + k * fs.rayDxExact)));
      v.rayDriftZ = std::max(v.rayDriftZ, std::abs(rz - (e.z + k * fs.rayDzExact)));
    }
    for (int64_t k : {int64_t(0), count}) {
      v.overflows += !fitsSigned(r.rx + k * fs.rayDx, rw.reg);
      v.overflows += !fitsSigned(r.rz + k * fs.rayDz, rw.reg);
    }
  }
  v.rayBound = accumulationBound(F, maxSteps);
  return v;
}

std::string csvHeader() {
  return "theta,phi,range,theta_x_deg,theta_y_deg,warp_drift,warp_bound,warp_row_errors,"
         "ray_drift_x,ray_drift_z,ray_bound,overflows,rays_active,rays_never_finish,rays_short,"
         "rays_long,rays_missed,samples_short,voxels_dropped,voxels_cropped,imaged,rmse,"
         "max_error,samples_lost,error\n";
}

std::string csvRow(const ViewResult& v) {
  std::ostringstream s;
  s.precision(9);
  s << v.theta << "," << v.phi << "," << v.range << "," << v.thetaXDeg << "," << v.thetaYDeg << ","
    << v.warpDrift << "," << v.warpBound << "," << v.warpRowErrors << "," << v.rayDriftX << ","
    << v.rayDriftZ << "," << v.rayBound << "," << v.overflows << "," << v.raysActive << ","
    << v.raysNeverFinish << "," << v.raysShort << "," << v.raysLong << "," << v.raysMissed << ","
    << v.samplesShort << "," << v.voxelsDropped << "," << v.voxelsCropped << "," << v.imaged
    << "," << v.rmse << "," << v.maxError << "," << v.samplesLost << ",\"" << v.error << "\"\n";
  return s.str();
}

json worstJson(const ViewResult& v, double value) {
  return json{{"theta", v.theta}, {"phi", v.phi}, {"range", v.range}, {"value", value}};
}

int run(int argc, char** argv) {
  CLI::App app{"Fixed-point stability of the arch model over a grid of views"};
  int n = 64, imageEvery = 0;
  std::vector<int> dimsArg;
  double thetaStep = 1, phiStep = 1;
  Formats formats;
  std::string csvPath, volumeKind = "spheres";
  bool check = false, quiet = false;
  app.add_option("--n", n, "Cube side")->check(CLI::Range(2, 8192));
  app.add_option("--dims", dimsArg, "X,Y,Z instead of a cube")->delimiter(',')->expected(3);
  app.add_option("--theta-step", thetaStep, "Degrees between thetas (0..359)")
      ->check(CLI::Range(0.001, 360.0));
  app.add_option("--phi-step", phiStep, "Degrees between phis (0..180)")
      ->check(CLI::Range(0.001, 180.0));
  app.add_option("--ray-frac-bits", formats.rayFracBits, "Ray register fraction bits");
  app.add_option("--warp-frac-bits", formats.warpFracBits, "V_y fraction bits");
  app.add_option("--coord-bits", formats.coordBits, "Coordinate bits (0: the narrowest)");
  app.add_option("--image-every", imageEvery,
                 "Render every K-th view with arch and golden (0: none)")
      ->check(CLI::Range(0, 1 << 30));
  app.add_option("--volume", volumeKind, "Phantom kind for the images")->capture_default_str();
  app.add_option("--csv", csvPath, "Per-view CSV");
  app.add_flag("--check", check, "Exit 1 on overflow, a never-ending ray or drift over its bound");
  app.add_flag("--quiet", quiet, "No progress line");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "stability: %s\n", e.what());
    return 2;
  }
  try {
    checkFormats(formats);
  } catch (const InputError& e) {
    std::fprintf(stderr, "stability: %s\n", e.what());
    return 2;
  }
  std::array<int, 3> dims{n, n, n};
  if (!dimsArg.empty()) dims = {dimsArg[0], dimsArg[1], dimsArg[2]};

  std::vector<std::pair<double, double>> views;
  for (double p = 0; p <= 180.0 + 1e-9; p += phiStep)
    for (double t = 0; t < 360.0 - 1e-9; t += thetaStep) views.emplace_back(t, std::min(p, 180.0));
  Volume vol;
  if (imageEvery > 0) vol = makePhantom(volumeKind, dims, PhantomOptions{});

  std::string csv = csvHeader();
  FrameSetup fs;
  ViewResult worstWarp, worstRayX, worstRayZ, worstRmse;
  double warpRatio = 0, rayRatio = 0, sumRmse = 0;
  long overflows = 0, neverFinish = 0, errors = 0, imaged = 0, raysShort = 0, raysLong = 0,
       raysMissed = 0, warpRowErrors = 0;
  uint64_t dropped = 0, lost = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    ViewResult v = studyView(dims, views[i].first, views[i].second, formats, fs);
    if (imageEvery > 0 && i % size_t(imageEvery) == 0 && v.error.empty()) {
      RenderParams p;
      p.threads = 1;
      ViewError e = compareView(vol, v.theta, v.phi, p, Engine::Arch, Engine::Golden, formats);
      v.imaged = true;
      v.rmse = e.rmse;
      v.maxError = e.maxError;
      v.samplesLost = e.testStats.value("samples_lost", uint64_t(0));
      ++imaged;
      sumRmse += v.rmse;
      lost += v.samplesLost;
      if (v.rmse >= worstRmse.rmse) worstRmse = v;
    }
    csv += csvRow(v);
    if (!v.error.empty()) {
      ++errors;
      continue;
    }
    if (v.warpDrift >= worstWarp.warpDrift) worstWarp = v;
    if (v.rayDriftX >= worstRayX.rayDriftX) worstRayX = v;
    if (v.rayDriftZ >= worstRayZ.rayDriftZ) worstRayZ = v;
    warpRatio = std::max(warpRatio, v.warpDrift / v.warpBound);
    rayRatio = std::max(rayRatio, std::max(v.rayDriftX, v.rayDriftZ) / std::max(v.rayBound, 1e-30));
    overflows += v.overflows;
    neverFinish += v.raysNeverFinish;
    raysShort += v.raysShort;
    raysLong += v.raysLong;
    raysMissed += v.raysMissed;
    warpRowErrors += v.warpRowErrors;
    dropped += v.voxelsDropped;
    if (!quiet && (i % 200 == 0 || i + 1 == views.size()))
      std::fprintf(stderr, "\rstability n=%d F=%d FW=%d: view %zu/%zu (theta %.0f phi %.0f)   ", n,
                   formats.rayFracBits, formats.warpFracBits, i + 1, views.size(), v.theta, v.phi);
  }
  if (!quiet) std::fprintf(stderr, "\n");
  if (!csvPath.empty()) {
    std::ofstream out(csvPath + ".tmp");
    out << csv;
    out.close();
    if (!out || std::rename((csvPath + ".tmp").c_str(), csvPath.c_str()) != 0) {
      std::fprintf(stderr, "stability: cannot write %s\n", csvPath.c_str());
      return 2;
    }
  }
  json s;
  s["dims"] = dims;
  s["views"] = views.size();
  s["ray_frac_bits"] = formats.rayFracBits;
  s["warp_frac_bits"] = formats.warpFracBits;
  s["refused"] = errors;
  s["overflows"] = overflows;
  s["rays_never_finish"] = neverFinish;
  s["worst_warp_drift"] = worstJson(worstWarp, worstWarp.warpDrift);
  s["worst_ray_drift_x"] = worstJson(worstRayX, worstRayX.rayDriftX);
  s["worst_ray_drift_z"] = worstJson(worstRayZ, worstRayZ.rayDriftZ);
  s["warp_drift_over_bound"] = warpRatio;
  s["ray_drift_over_bound"] = rayRatio;
  s["warp_row_errors"] = warpRowErrors;
  s["rays_short"] = raysShort;
  s["rays_long"] = raysLong;
  s["rays_missed"] = raysMissed;
  s["voxels_dropped"] = dropped;
  s["imaged_views"] = imaged;
  if (imaged > 0) {
    s["rmse_mean"] = sumRmse / double(imaged);
    s["worst_rmse"] = worstJson(worstRmse, worstRmse.rmse);
    s["samples_lost"] = lost;
  }
  std::cout << s.dump(2) << "\n";
  if (check) {
    bool ok = overflows == 0 && neverFinish == 0 && warpRatio <= 1.0 && rayRatio <= 1.0;
    if (!ok)
      std::fprintf(stderr,
                   "stability: FAILED: %ld overflows, %ld rays that never finish, drift/bound "
                   "warp %.3f ray %.3f\n",
                   overflows, neverFinish, warpRatio, rayRatio);
    return ok ? 0 : 1;
  }
  return 0;
}

}  // namespace
}  // namespace vr

int main(int argc, char** argv) { return vr::run(argc, argv); }
