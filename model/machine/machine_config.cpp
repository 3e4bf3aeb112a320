// The machine's parameters' table, and the check that reads it.
#include "model/machine/machine_config.h"

namespace vr {

const std::vector<Param<MachineConfig>>& machineParamTable() {
  using P = ParamSpec;
  using M = MachineConfig;
  static const std::vector<Param<M>> table = {
      bindParam(P::real("sys_mhz", "--sys-mhz", 0.1, 10000, "Machine: system clock, MHz"),
                &M::sysMHz),
      bindParam(P::real("warp_mhz", "--warp-mhz", 0.1, 10000, "Machine: warp-array clock, MHz"),
                &M::warpMHz),
      bindParam(P::real("ray_mhz", "--ray-mhz", 0.1, 10000, "Machine: ray-array clock, MHz"),
                &M::rayMHz),
      // A write packs one word a line into an access: a 64-bit mask of the lines taken.
      bindParam(P::integer("mem_lines", "--mem-lines", 1, 64, "Machine: parallel memory lines"),
                &M::memLines),
      // A whole number of bytes.
      bindParam(P::integer("mem_word_bits", "--mem-word-bits", 8, 8192,
                           "Machine: memory word width, bits")
                    .multiple(8),
                &M::memWordBits),
      bindParam(
          P::real("mem_ns", "--mem-ns", 0, 1e6, "Machine: memory access time, ns").openBelow(),
          &M::memNs),
      bindParam(P::integer("mem_mb", "--mem-mb", 1, 65536,
                           "Machine: memory capacity, both buffers, MB (each holds a volume)"),
                &M::memMB),
      bindParam(P::choice("mem_order", "--mem-order", {"column", "row"},
                          "Machine: the axis along a memory word: column (y' fastest, a column "
                          "read is contiguous) or row (x' fastest)"),
                &M::memOrder),
      bindParam(P::integer("fifo_depth", "--fifo-depth", 2, 65536,
                           "Machine: depth of each clock-crossing FIFO, columns"),
                &M::fifoDepth),
      bindParam(P::integer("sync_stages", "--sync-stages", 0, 4,
                           "Machine: flip-flops of each FIFO's pointer synchronisers"),
                &M::syncStages),
      bindParam(P::integer("shade_pipelines", "--shade-pipelines", 1, 65536,
                           "Machine: rendering pipelines (one sample a system clock each)"),
                &M::shadePipelines),
      bindParam(P::integer("shade_latency", "--shade-latency", 0, 1000,
                           "Machine: rendering pipeline latency, system clocks"),
                &M::shadeLatency),
      bindParam(P::integer("dsp_cycles_per_value", "--dsp-cycles-per-value", 0, 1000,
                           "Machine: DSP system clocks per start value it computes"),
                &M::dspCyclesPerValue),
      bindParam(P::real("warp2d_mhz", "--warp2d-mhz", 0.1, 10000,
                        "Machine: the final 2D warp's clock, MHz (--up, --upright warp)"),
                &M::warp2dMHz),
      bindParam(P::integer("warp2d_pixels", "--warp2d-pixels", 1, 64,
                           "Machine: output pixels the final 2D warp computes a clock"),
                &M::warp2dPixels),
  };
  return table;
}

void checkMachineConfig(const MachineConfig& c) { checkParams(machineParamTable(), c); }

}  // namespace vr
