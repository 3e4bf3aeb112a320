// The warp array's control (credit, ring of columns in flight) and its two data paths.
#include "model/machine/warp_array.h"

namespace vr::machine {

using namespace sc_core;

WarpArray::WarpArray(const sc_module_name& name, FrameContext& ctx,
                     const DoubleBufferedMemory& memory, bool rtl, int stages, int rows,
                     const ResolvedFormats& fmt)
    : sc_module(name),
      clk("clk"),
      frame_active("frame_active"),
      in("in"),
      out("out"),
      ctx_(ctx),
      memory_(memory),
      rtl_(rtl),
      stages_(stages),
      rows_(rows),
      pe_in("pe_in"),
      pe_out("pe_out") {
  ring_.resize(size_t(stages) + 1);
  poolSlots_ = ctx.config.fifoDepth + stages + 3;  // the FIFO after it, plus two
  pool_.assign(size_t(poolSlots_) * rows, 0);
  if (rtl_) {
    pes_ = std::make_unique<WarpArrayRtl>("pes", stages, rows, fmt);
    pe_in.init(rows);
    pe_out.init(rows);
    pes_->clk(clk);
    pes_->in(pe_in);
    pes_->out(pe_out);
  }
  SC_METHOD(clock);
  sensitive << clk.pos();
  dont_initialize();
}

const std::vector<int>& WarpArray::stageSources(int z) {
  if (cacheFrame_ != ctx_.frame) {
    stageCache_.clear();
    cacheFrame_ = ctx_.frame;
  }
  auto it = stageCache_.find(z);
  if (it == stageCache_.end()) {
    if (stageCache_.size() > 4) stageCache_.erase(stageCache_.begin());
    it = stageCache_.emplace(z, std::vector<int>{}).first;
    warpStageSources(ctx_.fs, z, it->second);
  }
  return it->second;
}

WarpVoxel WarpArray::registerAt(int stage, int row) {
  if (rtl_) return pes_->peAt(stage, row).v.read();
  // Stage s after edge t holds the column that entered at edge t - 1 - s, s + 1 steps on.
  if (edge_ < uint64_t(stage) + 1) return WarpVoxel{};
  const uint64_t entered = edge_ - 1 - stage;
  const Entry& e = ring_[entered % ring_.size()];
  if (!e.valid) return WarpVoxel{};
  const int src = stageSources(e.ref.z)[size_t(stage + 1) * rows_ + row];
  if (src < 0) return WarpVoxel{};
  return WarpVoxel{e.voxels[src], int16_t(warpTarget(ctx_.fs, src, e.ref.z)), true};
}

void WarpArray::clock() {
  ++edge_;
  Entry& e = ring_[edge_ % ring_.size()];
  // Leave: the column that entered n + 1 edges ago, into the pool and the FIFO (the credit
  // kept room for it).
  int wrote = 0;
  if (e.valid) {
    const int slot = poolNext_;
    poolNext_ = (poolNext_ + 1) % poolSlots_;
    uint8_t* dst = &pool_[size_t(slot) * rows_];
    if (rtl_) {
      for (int r = 0; r < rows_; ++r) {
        const WarpVoxel v = pe_out[r].read();
        dst[r] = v.valid ? v.va : 0;
      }
    } else {
      const int* src = ctx_.sourceOfRow(e.ref.z);
      for (int r = 0; r < rows_; ++r) dst[r] = src[r] >= 0 ? e.voxels[src[r]] : 0;
    }
    if (e.ref.pass == 0) {
      const WarpCounters& c = ctx_.planeCounts[e.ref.z];
      ctx_.stats.voxelsIn += c.voxelsIn;
      ctx_.stats.voxelsDropped += c.voxelsDropped;
      ctx_.stats.voxelsCropped += c.voxelsCropped;
    }
    ColumnRef ref = e.ref;
    ref.slot = slot;
    out->nb_write(ref);
    wrote = 1;
    --inFlight_;
  }
  // Enter: the next column if the FIFO ahead has room for it and every column in flight.
  e.valid = false;
  if (in->num_available() > 0) {
    if (out->num_free() - wrote - inFlight_ > 0) {
      in->nb_read(e.ref);
      e.valid = true;
      const uint8_t* src = memory_.column(e.ref.slot);
      e.voxels.assign(src, src + ctx_.ly);
      ++inFlight_;
    } else {
      ++ctx_.stats.warpBackpressure;
    }
  } else if (frame_active.read() && memory_.reading()) {
    ++ctx_.stats.warpStarved;
  }
  if (rtl_) {
    // The entering column at the array's inputs: voxel y' at row y' + entryOffset with its
    // target V_y from the row's adder.
    for (int r = 0; r < rows_; ++r) {
      const int y = r - ctx_.fs.entryOffset;
      if (e.valid && y >= 0 && y < ctx_.ly)
        pe_in[r].write(WarpVoxel{e.voxels[y], int16_t(warpTarget(ctx_.fs, y, e.ref.z)), true});
      else
        pe_in[r].write(WarpVoxel{});
    }
  }
}

}  // namespace vr::machine
