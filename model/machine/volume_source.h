// The host or acquisition device: writes each frame's volume into the double-buffered
// memory through TLM-2.0 (simple_initiator_socket, blocking transport), one world row of
// voxels a transaction, waiting the delay the memory annotates. It starts the next volume
// as soon as the memory has a free buffer, so volume k + 1 is written while frame k
// renders.
#pragma once

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <vector>

#include "model/machine/frame_context.h"

namespace vr::machine {

class VolumeSource : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<VolumeSource> socket;

  SC_HAS_PROCESS(VolumeSource);
  VolumeSource(const sc_core::sc_module_name& name, const std::vector<FrameRequest>& frames);

  uint64_t transactions = 0;

 private:
  void run();  // SC_THREAD
  void write(uint64_t address, const uint8_t* data, unsigned length);
  const std::vector<FrameRequest>& frames_;
};

}  // namespace vr::machine
