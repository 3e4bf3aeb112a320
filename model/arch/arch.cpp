// The arch engine: the stages in order, each a function of the one before.
#include "model/arch/arch.h"

#include <algorithm>
#include <thread>
#include <vector>

#include "model/arch/dsp_initialiser.h"
#include "model/arch/final_warp.h"
#include "model/arch/memory.h"
#include "model/arch/overflow.h"
#include "model/arch/ray_array.h"
#include "model/arch/shading.h"
#include "model/arch/warp_array.h"
#include "stimuli/errors.h"

namespace vr::arch {
namespace {

// One row of the ray array: the samples the PEs find, shaded and composited into the row.
void renderRow(const FrameSetup& fs, const WarpedVolume& warped, const ShadingTables& tables,
               int row, uint8_t* outRow, RowScratch& scratch, RowCounters& rc, uint64_t& shaded) {
  PixelAccum px;
  auto visit = [&](int, int x, int z, int fx, int fz, bool kept) {
    if (!kept) return true;
    const int density = fs.fmt.has(kAccuracyVyFrac)
                            ? windowDensityRows(windowAt(warped, x, row, z), fx, fz, fs.fmt)
                            : sampleDensity(warped, x, row, z, fx, fz, fs.fmt.rayFracBits);
    shaded += shadeAndComposite(tables, px, density, [&](uint32_t& shade, float& gradMag) {
      sampleShade(warped, fs, tables, x, row, z, fx, fz, shade, gradMag);
    });
    return !px.done;
  };
  auto done = [&](int j) {
    outRow[j] = pixelValue(tables, px);
    px = PixelAccum{};
  };
  walkRow(fs, row, scratch, rc, visit, done);
}

}  // namespace

Image render(const Volume& vol, const ViewDecomposition& view, const RenderParams& p,
             const Formats& formats, Stats* stats) {
  const int width = p.width > 0 ? p.width : defaultImageSize(vol);
  const int height = p.height > 0 ? p.height : defaultImageSize(vol);
  checkRenderParams(p);
  checkUpright(view, width, height, formats);

  // Memory: store the volume through the coordinate swap.
  // Each stage's storage is kept for this thread's next frame (no allocation, no page
  // faults in a --repeat loop). Worker threads must see this thread's instances, hence
  // the plain references.
  static thread_local LimitedVolume limitedStorage;
  static thread_local FrameSetup setupStorage;
  static thread_local WarpedVolume warpedStorage;
  LimitedVolume& limited = limitedStorage;
  FrameSetup& fs = setupStorage;
  WarpedVolume& warped = warpedStorage;
  storeSwapped(vol, view.swap, limited);
  // The occupancy map, as the memory's write side builds it (space leaping only).
  static thread_local OccupancyMap mapStorage;
  OccupancyMap& map = mapStorage;
  if (formats.skip & kSkipSpace)
    buildOccupancy(limited, occupancyClasses(p, formats), formats.skipBrick, map);
  // DSP: the frame's start values and increments, and the plan of the passes.
  initialiseFrame(view, limited.dims, width, height, formats, fs);
  const uint64_t overflows = stats ? countRegisterOverflows(fs) : 0;
  SkipCounters skipped;
  planPasses(fs, &map, skipped);
  int threads = p.threads > 0 ? p.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, height);
  // Warp array: rotate every column about X.
  WarpCounters wc;
  warpVolume(fs, limited, warped, wc, threads);
  // Ray array, shading, screen buffer: rows are independent.
  ShadingTables tables = makeShadingTables(p, fs.fmt);
  std::vector<uint8_t> arrayImage(size_t(width) * height, 0);
  std::vector<RowCounters> counters(threads);
  std::vector<uint64_t> shaded(threads, 0);
  auto work = [&](int t) {
    // Counters stay in this thread's frame until the end: shared cache lines would make
    // every sample of every thread contend for them.
    RowScratch scratch(size_t(fs.dims[0]) * fs.dims[2]);
    RowCounters rc;
    uint64_t shadedHere = 0;
    for (int row = t; row < height; row += threads)
      renderRow(fs, warped, tables, row, &arrayImage[size_t(row) * width], scratch, rc, shadedHere);
    counters[t] = rc;
    shaded[t] = shadedHere;
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();

  // Screen buffer: turn the arrays' image as the view decomposition says.
  Image img(width, height);
  if (view.upright.up == UpAxis::native) {
    for (int row = 0; row < height; ++row)
      for (int j = 0; j < width; ++j) {
        int col = view.screenMirror ? width - 1 - j : j;
        img.at(col, row) = arrayImage[size_t(row) * width + j] / 255.0f;
      }
  } else {
    // The upright screen: the address generator's quarter turn, then the final 2D warp.
    std::vector<uint8_t> screen = uprightImage(view, arrayImage, width, height, formats);
    for (size_t i = 0; i < screen.size(); ++i) img.pixels[i] = screen[i] / 255.0f;
  }

  if (stats) {
    Stats s;
    s.voxelsIn = wc.voxelsIn;
    s.voxelsDropped = wc.voxelsDropped;
    s.voxelsCropped = wc.voxelsCropped;
    for (uint64_t n : shaded) s.samplesShaded += n;
    for (const RowCounters& c : counters) {
      s.samples += c.samples;
      s.samplesLost += c.samplesLost;
      s.raysActive += c.raysActive;
      s.beyondTwo += c.beyondTwo;
      s.samplesSkipped += c.skipped;
      s.ertStopped += c.ertStopped;
      s.maxSamplesPerVoxelRay = std::max(s.maxSamplesPerVoxelRay, c.maxPerVoxelRay);
    }
    s.passes = fs.fmt.passes;
    s.rayWidth = fs.fmt.rayWidth;
    s.rayRows = fs.fmt.rayRows;
    s.fmt = fs.fmt;
    s.warpStages = fs.warpStages;
    s.rows = fs.height;
    s.coordBits = fs.fmt.coordBits;
    s.rowBits = fs.fmt.rowBits;
    s.rayFracBits = fs.fmt.rayFracBits;
    s.warpFracBits = fs.fmt.warpFracBits;
    s.registerOverflows = overflows;
    s.skip = skipped;
    *stats = s;
  }
  return img;
}

}  // namespace vr::arch
