// The ray array's control (phases, credit, delay lines, window builder) and its two data
// paths.
#include "model/machine/ray_array.h"

#include <algorithm>
#include <cstring>

namespace vr::machine {

using namespace sc_core;

RayArray::RayArray(const sc_module_name& name, FrameContext& ctx, const WarpArray& warp, bool rtl,
                   int rows, int cols, const ResolvedFormats& fmt, bool record)
    : sc_module(name),
      clk("clk"),
      setup_ready("setup_ready"),
      passes_ready("passes_ready"),
      in("in"),
      out("out"),
      frame_done("frame_done"),
      passes_done("passes_done"),
      ctx_(ctx),
      warp_(warp),
      rtl_(rtl),
      record_(record && !rtl),
      rows_(rows),
      cols_(cols),
      pe_load("pe_load"),
      pe_lx("pe_lx"),
      pe_lz("pe_lz"),
      pe_in("pe_in"),
      pe_out("pe_out"),
      pe_ld("pe_ld") {
  emittedRing_.resize(size_t(cols) + 1);
  batches_.resize(size_t(ctx.config.fifoDepth) + cols + 5);  // the FIFO after it, plus three
  for (ExitColumn& c : exitBuf_) {
    c.va.assign(rows, 0);
    c.vb.assign(rows, 0);
    c.vc.assign(rows, 0);
  }
  rays_.assign(size_t(rows) * cols, RayRegs{});
  next_.assign(size_t(rows) * cols, -1);
  committed_.assign(size_t(rows) * cols, RayLoad{});
  if (record_) pending_.resize(size_t(rows) * cols);
  if (rtl_) {
    pes_ = std::make_unique<RayArrayRtl>("pes", rows, cols, fmt);
    pe_in.init(rows);
    pe_out.init(rows);
    pe_ld.init(rows);
    pes_->clk(clk);
    pes_->load(pe_load);
    pes_->l_x(pe_lx);
    pes_->l_z(pe_lz);
    pes_->in(pe_in);
    pes_->ld_in(pe_ld);
    pes_->out(pe_out);
  }
  SC_METHOD(clock);
  sensitive << clk.pos();
  dont_initialize();
}

uint8_t RayArray::delayed(int z, int x, int row) const {
  if (z < 0 || z >= ctx_.lz) return 0;
  return planes_[(size_t(z % ringPlanes_) * ctx_.lx + x) * rows_ + row];
}

// The slot as it enters row y: the voxel's column and plane, V_a, V_b, V_c from the delay
// lines, no intersections yet.
RayStreamSlot RayArray::enteringSlot(const Emitted& e, int y) const {
  RayStreamSlot s;
  s.valid = true;
  s.vx = uint16_t(e.x);
  s.vz = uint16_t(e.z);
  s.va = delayed(e.z + 1, e.x, y);
  s.vb = delayed(e.z, e.x, y);
  s.vc = delayed(e.z - 1, e.x, y);
  return s;
}

// The DSP's word for PE x of row y in a pass (an idle PE past the image's last column gets
// an inactive ray).
RayLoad RayArray::loadWord(int pass, int x, int y) const {
  RayLoad w;
  const int j = ctx_.passFirst(pass) + x;
  if (j > ctx_.passLast(pass)) return w;
  w.ray = ctx_.fs.rays[size_t(y) * ctx_.width + j];
  w.dx = ctx_.fs.rayDx;
  w.dz = ctx_.fs.rayDz;
  w.pixel = uint16_t(j);
  return w;
}

void RayArray::beginFrame() {
  frame_ = ctx_.frame;
  pass_ = 0;
  // Enough planes of delay line that a slot's window is still there when it leaves PE 0.
  ringPlanes_ = 3 + (cols_ + 3 + ctx_.lx - 1) / ctx_.lx + 1;
  planes_.assign(size_t(ringPlanes_) * ctx_.lx * rows_, 0);
  head_.assign(size_t(ctx_.lx) * ctx_.lz, -1);
  if (rtl_) {
    rtlBase_ = pes_->counters();
    pe_lx.write(uint16_t(ctx_.lx));
    pe_lz.write(uint16_t(ctx_.lz));
  }
}

// The load phase is over (the PEs latch the last word at this edge): the rays of the pass
// are in the PEs; each waits in the calendar at the stream position of its first voxel.
void RayArray::beginPass() {
  popped_ = emitted_ = 0;
  p0_->valid = p1_->valid = cur_->valid = false;
  for (int y = 0; y < rows_; ++y)
    for (int x = 0; x < cols_; ++x) {
      const RayLoad w = loadWord(pass_, x, y);
      if (w.ray.active) ++ctx_.stats.raysActive;
      if (rtl_) continue;
      const int id = y * cols_ + x;
      rays_[id] = w.ray;
      if (w.ray.active) {
        const int F = ctx_.fs.fmt.rayFracBits;
        const int k = cellOf(w.ray.rz, F) * ctx_.lx + ctx_.orderOfX(cellOf(w.ray.rx, F));
        next_[id] = head_[k];
        head_[k] = id;
      }
    }
}

void RayArray::commitTo(int id, uint64_t edge) {
  auto& q = pending_[id];
  while (!q.empty() && q.front().first <= edge) {
    committed_[id] = q.front().second;
    q.pop_front();
  }
}

RayLoad RayArray::regsAt(int x, int y) {
  if (rtl_) return pes_->peAt(x, y).r.read();
  const int id = y * cols_ + x;
  if (!record_) return RayLoad{};
  commitTo(id, edge_);
  return committed_[id];
}

RayStreamSlot RayArray::slotAt(int x, int y) {
  if (rtl_) return pes_->peAt(x, y).out.read();
  // PE x's stream register after edge t holds the slot that entered at edge t - cols + x,
  // with what PEs cols-1 .. x wrote into it.
  if (edge_ + x < uint64_t(cols_)) return RayStreamSlot{};
  const Emitted& e = emittedRing_[(edge_ - cols_ + x) % emittedRing_.size()];
  if (!e.valid) return RayStreamSlot{};
  RayStreamSlot s = enteringSlot(e, y);
  for (const RowHit& h : e.hits) {
    if (h.row != y) continue;
    for (int i = 0; i < h.count; ++i)
      if (h.writer[i] >= x) s.pv[i] = h.pv[i];
  }
  return s;
}

// Slot k of the pass enters every row. cycle: the rays waiting on its voxel step now, in
// each row from the highest PE down (the order the slot meets them); rtl: the row inputs.
void RayArray::emit(int k) {
  Emitted& e = emittedRing_[edge_ % emittedRing_.size()];
  e.valid = true;
  e.pass = pass_;
  e.z = k / ctx_.lx;
  e.x = ctx_.xOfOrder(k % ctx_.lx);
  e.hits.clear();
  ++inFlight_;
  if (rtl_) {
    for (int y = 0; y < rows_; ++y) pe_in[y].write(enteringSlot(e, y));
    return;
  }
  // Row by row, the highest PE first: sort by key row * cols + (cols - 1 - x), which is
  // 2 row cols + cols - 1 - id for id = row cols + x (plain integers, no divisions).
  bucket_.clear();
  for (int id = head_[k]; id >= 0; id = next_[id]) {
    const int row = id / cols_;
    bucket_.push_back(2 * row * cols_ + cols_ - 1 - id);
  }
  head_[k] = -1;
  if (bucket_.empty()) return;
  std::sort(bucket_.begin(), bucket_.end());
  for (int& key : bucket_) {
    const int row = key / cols_;
    key = 2 * row * cols_ + cols_ - 1 - key;  // back to the id (the map is its own inverse)
  }
  const int F = ctx_.fs.fmt.rayFracBits;
  RayPeCounters counters;
  size_t i = 0;
  while (i < bucket_.size()) {
    const int row = bucket_[i] / cols_;
    RayStreamSlot s;
    s.valid = true;
    s.vx = uint16_t(e.x);
    s.vz = uint16_t(e.z);
    RowHit hit;
    hit.row = uint16_t(row);
    for (; i < bucket_.size() && bucket_[i] / cols_ == row; ++i) {
      const int id = bucket_[i], x = id % cols_;
      const RayLoad w = loadWord(pass_, x, row);
      const RayPeConfig c{w.dx, w.dz, w.pixel, ctx_.lx, ctx_.lz, F, ctx_.fs.fmt.pvSlots};
      RayRegs& ray = rays_[id];
      const int before = hit.count;
      const int taken = rayPeStep(ray, c, s, counters);
      ctx_.stats.maxSamplesPerVoxelRay = std::max(ctx_.stats.maxSamplesPerVoxelRay, taken);
      int filled = 0;
      while (filled < ctx_.fs.fmt.pvSlots && s.pv[filled].valid) ++filled;
      for (int j = before; j < filled; ++j) {
        hit.pv[j] = s.pv[j];
        hit.writer[j] = int16_t(x);
      }
      hit.count = uint8_t(filled);
      if (record_) {
        // The PE's registers change when the slot reaches it: cols - 1 - x edges on.
        RayLoad after = w;
        after.ray = ray;
        pending_[id].emplace_back(edge_ + 1 + (cols_ - 1 - x), after);
      }
      if (ray.active) {
        const int kNext = cellOf(ray.rz, F) * ctx_.lx + ctx_.orderOfX(cellOf(ray.rx, F));
        if (kNext > k) {  // else the ray is left behind (a third sample: never, see docs)
          next_[id] = head_[kNext];
          head_[kNext] = id;
        }
      }
    }
    if (hit.count > 0) e.hits.push_back(hit);
  }
  ctx_.stats.samples += counters.samples;
  ctx_.stats.samplesLost += counters.samplesLost;
  ctx_.stats.beyondTwo += counters.beyondTwo;
}

// Gather the windows of column c's intersections (a, b: the slots that left before and
// after it, used where they are its neighbours in x) into a batch.
void RayArray::finishColumn(const ExitColumn& c, const ExitColumn* a, const ExitColumn* b,
                            int& wrote) {
  if (!c.valid || c.hits.empty()) return;
  const ExitColumn* side[3] = {nullptr, &c, nullptr};  // x - 1, x, x + 1
  for (const ExitColumn* n : {a, b}) {
    if (!n || !n->valid || n->pass != c.pass || n->z != c.z) continue;
    if (n->x == c.x - 1) side[0] = n;
    if (n->x == c.x + 1) side[2] = n;
  }
  const int slot = batchNext_;
  batchNext_ = (batchNext_ + 1) % int(batches_.size());
  std::vector<ShadeJob>& jobs = batches_[slot];
  jobs.clear();
  for (const RowHit& h : c.hits)
    for (int i = 0; i < h.count; ++i) {
      ShadeJob job;
      job.pixel = h.pv[i].pixel;
      job.row = h.row;
      job.fx = h.pv[i].fx;
      job.fz = h.pv[i].fz;
      for (int dy = 0; dy < 3; ++dy) {
        const int row = int(h.row) + dy - 1;
        if (row < 0 || row >= rows_) continue;
        for (int dx = 0; dx < 3; ++dx) {
          const ExitColumn* col = side[dx];
          if (!col) continue;
          job.window.v[0][dy][dx] = col->vc[row];
          job.window.v[1][dy][dx] = col->vb[row];
          job.window.v[2][dy][dx] = col->va[row];
        }
      }
      jobs.push_back(job);
    }
  out->nb_write(BatchRef{frame_, slot, int(jobs.size())});
  ++wrote;
}

// PE 0's outputs: the slot that entered cols + 1 edges ago leaves; the window builder
// finishes the slot before it.
void RayArray::exitStage(int& wrote) {
  const Emitted& e = emittedRing_[edge_ % emittedRing_.size()];
  if (!e.valid) return;
  ExitColumn& c = *cur_;
  c.valid = true;
  c.pass = e.pass;
  c.x = e.x;
  c.z = e.z;
  c.hits.clear();
  if (rtl_) {
    for (int y = 0; y < rows_; ++y) {
      const RayStreamSlot s = pe_out[y].read();
      c.va[y] = s.va;
      c.vb[y] = s.vb;
      c.vc[y] = s.vc;
      if (!s.pv[0].valid) continue;
      RowHit h;
      h.row = uint16_t(y);
      while (h.count < ctx_.fs.fmt.pvSlots && s.pv[h.count].valid) {
        h.pv[h.count] = s.pv[h.count];
        ++h.count;
      }
      c.hits.push_back(h);
    }
  } else {
    // The three planes of the slot's column, whole rows at a time from the delay lines.
    auto copyPlane = [&](int z, std::vector<uint8_t>& dst) {
      if (z < 0 || z >= ctx_.lz)
        std::fill(dst.begin(), dst.end(), 0);
      else
        std::memcpy(dst.data(), &planes_[(size_t(z % ringPlanes_) * ctx_.lx + e.x) * rows_], rows_);
    };
    copyPlane(e.z + 1, c.va);
    copyPlane(e.z, c.vb);
    copyPlane(e.z - 1, c.vc);
    c.hits = e.hits;
  }
  finishColumn(*p1_, p0_, cur_, wrote);
  ExitColumn* oldest = p0_;
  p0_ = p1_;
  p1_ = cur_;
  cur_ = oldest;
  cur_->valid = false;
  --inFlight_;
}

void RayArray::clock() {
  ++edge_;
  int wrote = 0;
  exitStage(wrote);
  emittedRing_[edge_ % emittedRing_.size()].valid = false;
  if (rtl_) {
    pe_load.write(false);
    for (int y = 0; y < rows_; ++y) pe_in[y].write(RayStreamSlot{});
  }
  if (rtl_) {
    // Samples the PEs took at this edge (instrumentation).
    for (int y = 0; y < rows_; ++y)
      for (int x = 0; x < cols_; ++x)
        ctx_.stats.maxSamplesPerVoxelRay =
            std::max(ctx_.stats.maxSamplesPerVoxelRay, pes_->peAt(x, y).taken);
  }
  const bool active = ctx_.frame >= 0 && setup_ready.read();
  if (active && ctx_.frame != frame_) beginFrame();
  switch (phase_) {
    case Phase::Idle:
      if (!active || doneFrame_ == ctx_.frame || passes_ready.read() <= pass_) {
        if (active && doneFrame_ != ctx_.frame) ++ctx_.stats.rayIdleCycles;
        return;
      }
      phase_ = Phase::Load;
      loadStep_ = 0;
      if (record_) {
        // The load chain: after load edge L, PE x holds the word for PE x + L - cols, or
        // what PE x + L held before.
        for (int y = 0; y < rows_; ++y) {
          std::vector<RayLoad> before(cols_);
          for (int x = 0; x < cols_; ++x) {
            const int id = y * cols_ + x;
            commitTo(id, ~uint64_t(0));
            before[x] = committed_[id];
          }
          for (int x = 0; x < cols_; ++x)
            for (int L = 1; L <= cols_; ++L) {
              const RayLoad v = x + L >= cols_ ? loadWord(pass_, x + L - cols_, y) : before[x + L];
              pending_[y * cols_ + x].emplace_back(edge_ + L, v);
            }
        }
      }
      [[fallthrough]];
    case Phase::Load:
      ++ctx_.stats.rayLoadCycles;
      if (rtl_) {
        pe_load.write(true);
        for (int y = 0; y < rows_; ++y) pe_ld[y].write(loadWord(pass_, loadStep_, y));
      }
      if (++loadStep_ == cols_) {
        phase_ = Phase::Stream;
        beginPass();
      }
      return;
    case Phase::Stream: {
      const int total = ctx_.lx * ctx_.lz;
      // Fill: the first plane only enters the delay lines. Then each column that arrives
      // completes the slot a plane behind it; the last plane's slots flush without one.
      const bool needPop = popped_ < total;
      const bool needEmit = popped_ >= ctx_.lx;
      if (needPop && in->num_available() == 0) {
        ++ctx_.stats.rayStarved;
        return;
      }
      if (needEmit && out->num_free() - wrote - inFlight_ - 1 < 1) {
        ++ctx_.stats.rayBackpressure;
        return;
      }
      if (needPop) {
        ColumnRef c;
        in->nb_read(c);
        std::memcpy(&planes_[(size_t(c.z % ringPlanes_) * ctx_.lx + c.x) * rows_],
                    warp_.column(c.slot), rows_);
        ++popped_;
      }
      if (needEmit) emit(emitted_++);
      if (emitted_ == total) phase_ = Phase::Drain;
      return;
    }
    case Phase::Drain:
      ++ctx_.stats.rayDrainCycles;
      if (inFlight_ > 0) return;
      // Every slot has left: the builder's last column has no right-hand neighbour.
      finishColumn(*p1_, p0_, nullptr, wrote);
      p0_->valid = p1_->valid = false;
      if (rtl_) {
        // The PEs' own counters, since the frame began.
        const RayPeCounters c = pes_->counters();
        ctx_.stats.samples = c.samples - rtlBase_.samples;
        ctx_.stats.samplesLost = c.samplesLost - rtlBase_.samplesLost;
        ctx_.stats.beyondTwo = c.beyondTwo - rtlBase_.beyondTwo;
      }
      passes_done.write(pass_ + 1);
      if (++pass_ == ctx_.passes) {
        doneFrame_ = ctx_.frame;
        frame_done.write(ctx_.frame);
      }
      phase_ = Phase::Idle;
      return;
  }
}

}  // namespace vr::machine
