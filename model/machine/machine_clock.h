// The machine's clocks: an sc_clock that, when nothing needs its level or its falling edge
// (no waveform, no per-PE modules, no process on negedge or value change), does not toggle:
// one timed wake-up a period notifies the rising edge, a delta later as sc_clock's own
// (so every clocked process runs in the same delta cycle either way). A shortcut of the
// simulator (model/arch/shortcuts.h): the edges, their times and order are sc_clock's.
// With a ClockScheduler (Top's three clocks), one process calls every clocked process at
// its edges instead, ahead of the kernel while nothing is due (docs/architecture.md, "The
// simulator's shortcuts").
#pragma once

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#ifndef SC_INCLUDE_DYNAMIC_PROCESSES  // sc_spawn
#define SC_INCLUDE_DYNAMIC_PROCESSES
#endif
#include <systemc>
#include <vector>

#include "model/arch/shortcuts.h"

namespace vr::machine {

class ClockScheduler;

// The machine's time. While the clock scheduler runs edges ahead of the kernel (below) it is
// the edge being run; otherwise the kernel's. The clocked processes read it instead of
// sc_time_stamp(), and the channels they use (CdcFifo) hand their update to the scheduler
// while it runs ahead, which applies it after the edge's processes, as the kernel's update
// phase would.
class MachineTime {
 public:
  struct Channel {
    virtual ~Channel() = default;
    virtual void commitNow() = 0;  // the channel's update()
    bool queued = false;
  };
  static uint64_t now() { return st().ahead ? st().t : sc_core::sc_time_stamp().value(); }
  // As sc_time_stamp().to_seconds() * 1e9, bit for bit.
  static double nowNs() { return sc_core::sc_time::from_value(now()).to_seconds() * 1e9; }
  // SC_ZERO_TIME at the machine's time: the next delta after the edge being run.
  // The scheduler then returns to the kernel after the edge.
  static sc_core::sc_time deltaAfterEdge() {
    if (!st().ahead) return sc_core::SC_ZERO_TIME;
    st().notified = true;
    return sc_core::sc_time::from_value(st().t - sc_core::sc_time_stamp().value());
  }
  // A channel's update request: kept for the scheduler's commit while it runs ahead.
  static bool defer(Channel* c) {
    if (!st().ahead) return false;
    if (!c->queued) {
      c->queued = true;
      st().dirty.push_back(c);
    }
    return true;
  }
  // A channel whose events a process waits on: the scheduler must not run ahead.
  static void watched() { ++st().watchedChannels; }

 private:
  friend class ClockScheduler;
  struct State {
    bool ahead = false, notified = false;  // notified: a timed notification while ahead
    uint64_t t = 0;
    int watchedChannels = 0;
    std::vector<Channel*> dirty;
  };
  static State& st() { return state_; }
  static State state_;
  static void commit() {
    State& s = st();
    for (size_t i = 0; i < s.dirty.size(); ++i) {
      s.dirty[i]->queued = false;
      s.dirty[i]->commitNow();
    }
    s.dirty.clear();
  }
};
inline MachineTime::State MachineTime::state_;

class MachineClock : public sc_core::sc_clock {
 public:
  MachineClock(const char* name, const sc_core::sc_time& period) : sc_clock(name, period) {}

  // The level will be read or traced: toggle it (decided when elaboration ends).
  void requireLevel() { level_ = true; }
  bool toggles() const { return !fast_; }
  // Without toggling: no rising edge until resumeAt (the machine is idle until then).
  void startParked() { parkRequested_ = true; }
  bool parked() const { return parked_; }
  // The rising edges resume from the first at or after now (this delta, if one is now);
  // the edges skipped since time 0 are counted.
  inline void resumeAt(const sc_core::sc_time& now);
  // Rising edges no process saw (parked).
  uint64_t edgesSkipped() const { return skipped_; }
  // The rising edges go to a scheduler that calls the clocked processes itself (it decides
  // when elaboration ends whether it takes over: see ClockScheduler).
  void scheduledBy(ClockScheduler* s) { sched_ = s; }

  const sc_core::sc_event& posedge_event() const override { return rise_; }
  const sc_core::sc_event& negedge_event() const override {
    level_ = true;
    return sc_clock::negedge_event();
  }
  const sc_core::sc_event& value_changed_event() const override {
    level_ = true;
    return sc_clock::value_changed_event();
  }

 protected:
  inline void before_end_of_elaboration() override;
  void spawnTick() {
    sc_core::sc_spawn_options o;
    o.spawn_method();
    o.dont_initialize();
    o.set_sensitivity(&wake_);
    sc_core::sc_spawn([this] { tick(); }, sc_core::sc_gen_unique_name("tick"), &o);
    if (parkRequested_)
      parked_ = true;
    else
      wake_.notify(sc_core::SC_ZERO_TIME);  // the first rising edge at time 0, as sc_clock's
  }
  // The toggling clock: the rising edge's event in the delta its level rises.
  void update() override {
    const bool was = read();
    sc_clock::update();
    if (!was && read()) rise_.notify(sc_core::SC_ZERO_TIME);
  }

 private:
  void tick() {
    rise_.notify(sc_core::SC_ZERO_TIME);
    wake_.notify(period());
  }
  friend class ClockScheduler;
  mutable bool level_ = false;
  bool fast_ = false, parkRequested_ = false, parked_ = false;
  uint64_t skipped_ = 0;
  sc_core::sc_event rise_, wake_;
  ClockScheduler* sched_ = nullptr;
};

// One scheduler for a machine's clocks (a simulator shortcut): one SC_METHOD, woken once a
// time step at the next rising edge of any of its clocks, calls the clocked processes of the
// clocks whose edge it is, in the order the kernel runs them on their own (a domain's
// processes in the order given to add; the domains in the order added: the kernel's order
// across domains is its timed queue's, and nothing between domains depends on it: they meet
// through CdcFifos and signals only, which act from the other side's next edge). The
// rising-edge events are then never notified: no delta cycle, no event and no process
// dispatch an edge. Exact: the edges are the clocks' own (whole periods from time 0, or
// from the first at or after a parked clock's resume), and the processes run in the delta
// they ran in before, one after the timed wake-up: the scheduler runs in the wake-up's delta
// when nothing else is pending at that time (then the delta after it holds nothing else
// either), and defers itself to the next delta when something is (a host transaction at the
// time of an edge). It takes over only when no clock's level is needed (no waveform, no
// per-PE modules, no process on a falling edge or value change) and the shortcuts are on;
// otherwise each clock runs as before.
class ClockScheduler {
 public:
  // The clock's processes, called at each of its rising edges in this order.
  void add(MachineClock& clock, std::vector<std::function<void()>> edge) {
    clock.scheduledBy(this);
    domains_.push_back(Domain{&clock, uint64_t(clock.period().value()), 0, std::move(edge)});
  }
  // A condition of its own on taking over (checked when it decides).
  void onlyIf(std::function<bool()> condition) { condition_ = std::move(condition); }
  // Whether it calls the processes (decided once, when the first clock's elaboration ends).
  bool takesOver() {
    if (!decided_) {
      decided_ = true;
      active_ = simulatorShortcuts() && !domains_.empty();
      for (const Domain& d : domains_) active_ = active_ && !d.clock->level_;
      if (active_ && condition_) active_ = condition_();
    }
    return active_;
  }
  // The last edge whose processes ran (the machine's time when the run stopped, which may be
  // ahead of the kernel's).
  sc_core::sc_time lastEdge() const { return sc_core::sc_time::from_value(last_); }

 private:
  friend class MachineClock;
  struct Domain {
    MachineClock* clock;
    uint64_t period, next;  // the next rising edge's time (sc_time value)
    std::vector<std::function<void()>> edge;
  };
  static constexpr uint64_t kNone = ~uint64_t(0);

  void start() {
    if (started_) return;
    started_ = true;
    for (Domain& d : domains_) d.clock->parked_ = d.clock->parkRequested_;
    sc_core::sc_spawn_options o;
    o.spawn_method();
    o.dont_initialize();
    o.set_sensitivity(&wake_);
    sc_core::sc_spawn([this] { run(); }, sc_core::sc_gen_unique_name("clocks"), &o);
    arm(0, true);  // the first rising edges at time 0, as sc_clock's (unless parked)
  }
  // A parked clock's first edge: at now (in the next delta, as its own tick's) or later.
  void resumed(MachineClock& clock, uint64_t edge, uint64_t now) {
    for (Domain& d : domains_)
      if (d.clock == &clock) d.next = edge;
    arm(now, false);
  }
  // Wake at the earliest next edge (earlier than what is pending: a later one is re-armed
  // when the wake-up runs). timed: a wake-up the kernel's timed queue would give a clock.
  void arm(uint64_t now, bool timed) {
    const uint64_t t = nextEdge();
    if (t == kNone || t >= pending_) return;
    pending_ = t;
    timed_ = timed || t > now;
    wake_.notify(sc_core::sc_time::from_value(t - now));
  }
  void run() {
    const uint64_t now = sc_core::sc_time_stamp().value();
    if (timed_ && sc_core::sc_pending_activity_at_current_time()) {
      timed_ = false;  // something else at this time: the edges a delta later, as before
      sc_core::next_trigger(sc_core::SC_ZERO_TIME);
      return;
    }
    pending_ = kNone;
    // Ahead of the kernel only from a wake-up's own delta (nothing else ran or waits in it)
    // and while no process waits on a channel's event.
    if (!timed_ || MachineTime::st().watchedChannels > 0 || !runsAhead()) {
      step(now);
      last_ = now;
      arm(now, true);
      return;
    }
    // Edges ahead of the kernel: while the edges run leave nothing for the kernel to do (no
    // signal written, no event notified, not stopped) and its next timed activity (a host
    // transaction, a buffer filled, another clock) is later than the next edge, the next
    // edge's processes run at once, at the machine's time, and the channels' updates after
    // them. Once something is left for the kernel (it acts at its own time, which no one
    // in between could see differ) or the kernel has something due, the scheduler waits
    // for the next edge as above.
    struct Ahead {
      MachineTime::State& m = MachineTime::st();
      Ahead() { m.ahead = true; }
      ~Ahead() { m.ahead = false; }
    } ahead;
    sc_core::sc_simcontext* const kernel = sc_core::sc_get_curr_simcontext();
    const uint64_t due = now + sc_core::sc_time_to_pending_activity(kernel).value();
    ahead.m.notified = false;
    uint64_t t = now;
    for (;;) {
      ahead.m.t = t;
      step(t);
      MachineTime::commit();
      last_ = t;
      if (ahead.m.notified || kernel->sim_status() != sc_core::SC_SIM_OK ||
          sc_core::sc_pending_activity_at_current_time(kernel))
        break;
      const uint64_t next = nextEdge();
      if (next >= due) break;  // (kNone too)
      t = next;
    }
    ahead.m.ahead = false;
    arm(now, true);
  }
  // The clocks' processes at their edges at t.
  void step(uint64_t t) {
    for (Domain& d : domains_) {
      if (d.clock->parked_ || d.next != t) continue;
      for (const std::function<void()>& f : d.edge) f();
      d.next += d.period;
    }
  }
  uint64_t nextEdge() const {
    uint64_t t = kNone;
    for (const Domain& d : domains_)
      if (!d.clock->parked_ && d.next < t) t = d.next;
    return t;
  }
  // Running ahead is a shortcut of its own (VRSIM_NO_SCHEDULER_AHEAD=1 keeps the scheduler
  // one wake-up an edge; both are off with the shortcuts).
  static bool runsAhead() {
    static const bool on = [] {
      const char* v = std::getenv("VRSIM_NO_SCHEDULER_AHEAD");
      return !(v && *v && std::strcmp(v, "0") != 0);
    }();
    return on;
  }

  std::vector<Domain> domains_;
  std::function<bool()> condition_;
  bool decided_ = false, active_ = false, started_ = false, timed_ = false;
  uint64_t pending_ = kNone;  // the time of the wake-up pending (or deferred to)
  uint64_t last_ = 0;         // the last edge run
  sc_core::sc_event wake_;
};

inline void MachineClock::before_end_of_elaboration() {
  fast_ = !level_ && simulatorShortcuts();
  if (!fast_) {
    sc_clock::before_end_of_elaboration();
    return;
  }
  if (sched_ && sched_->takesOver()) {
    sched_->start();
    return;
  }
  spawnTick();
}

inline void MachineClock::resumeAt(const sc_core::sc_time& now) {
  if (!parked_) return;
  parked_ = false;
  const uint64_t p = period().value(), t = now.value(), k = (t + p - 1) / p;
  skipped_ = k;
  if (sched_ && sched_->takesOver())
    sched_->resumed(*this, k * p, t);
  else if (k * p == t)
    tick();
  else
    wake_.notify(sc_core::sc_time::from_value(k * p - t));
}

}  // namespace vr::machine
