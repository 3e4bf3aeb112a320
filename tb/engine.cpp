// Engine dispatch.
#include "tb/engine.h"

#include "model/arch.h"
#include "stimuli/errors.h"
#include "tb/golden/golden.h"

namespace vr {

Engine parseEngine(const std::string& name) {
  if (name == "golden") return Engine::Golden;
  if (name == "arch") return Engine::Arch;
  if (name == "cycle") return Engine::Cycle;
  if (name == "rtl") return Engine::Rtl;
  throw InputError("unknown engine '" + name + "' (golden, arch, cycle or rtl)");
}

const char* engineName(Engine e) {
  switch (e) {
    case Engine::Golden:
      return "golden";
    case Engine::Arch:
      return "arch";
    case Engine::Cycle:
      return "cycle";
    case Engine::Rtl:
      return "rtl";
  }
  return "?";
}

void checkEngineBuilt(Engine e, bool wantVcd) {
  if (e != Engine::Golden && e != Engine::Arch)
    throw NotBuiltError(std::string("engine '") + engineName(e) + "' is not built yet");
  if (wantVcd) throw NotBuiltError("--vcd: waveforms come with the SystemC engines, not built yet");
}

Image renderFrame(Engine e, const Volume& vol, const ViewDecomposition& view, const RenderParams& p,
                  const Formats& formats, nlohmann::ordered_json& stats, const std::string&) {
  checkEngineBuilt(e, false);
  if (e == Engine::Arch) {
    arch::Stats as;
    Image img = arch::render(vol, view, p, formats, &as);
    stats["voxels_in"] = as.voxelsIn;
    stats["voxels_dropped"] = as.voxelsDropped;
    stats["voxels_cropped"] = as.voxelsCropped;
    stats["rays_active"] = as.raysActive;
    stats["samples"] = as.samples;
    stats["samples_lost"] = as.samplesLost;
    stats["samples_shaded"] = as.samplesShaded;
    stats["max_samples_per_voxel_ray"] = as.maxSamplesPerVoxelRay;
    stats["samples_beyond_two"] = as.beyondTwo;
    stats["ray_passes"] = as.passes;
    stats["ray_width"] = as.rayWidth;
    stats["warp_stages"] = as.warpStages;
    stats["warp_rows"] = as.rows;
    stats["formats"] = {{"coord_bits", as.coordBits},
                        {"row_bits", as.rowBits},
                        {"ray_frac_bits", as.rayFracBits},
                        {"warp_frac_bits", as.warpFracBits}};
    return img;
  }
  golden::Camera cam{view.e, view.u, view.v};
  golden::Stats gs;
  Image img = golden::render(vol, cam, p, &gs);
  stats["rays"] = gs.rays;
  stats["samples"] = gs.samples;
  stats["rays_terminated_early"] = gs.raysTerminatedEarly;
  stats["samples_skipped"] = gs.samplesSkipped;
  return img;
}

}  // namespace vr
