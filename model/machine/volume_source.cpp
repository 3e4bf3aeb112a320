// The host's writes.
#include "model/machine/volume_source.h"

#include <cstring>

#include "model/machine/double_buffered_memory.h"

namespace vr::machine {

using namespace sc_core;

VolumeSource::VolumeSource(const sc_module_name& name, const std::vector<FrameRequest>& frames)
    : sc_module(name), socket("socket"), frames_(frames) {
  SC_THREAD(run);
}

void VolumeSource::write(uint64_t address, const uint8_t* data, unsigned length) {
  tlm::tlm_generic_payload trans;
  sc_time delay = SC_ZERO_TIME;
  trans.set_command(tlm::TLM_WRITE_COMMAND);
  trans.set_address(address);
  trans.set_data_ptr(const_cast<uint8_t*>(data));
  trans.set_data_length(length);
  trans.set_streaming_width(length);
  trans.set_byte_enable_ptr(nullptr);
  trans.set_dmi_allowed(false);
  trans.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  socket->b_transport(trans, delay);
  if (trans.is_response_error())
    SC_REPORT_ERROR("vr/machine", ("memory refused a write: " + trans.get_response_string()).c_str());
  ++transactions;
  wait(delay);
}

void VolumeSource::run() {
  for (const FrameRequest& f : frames_) {
    const Volume& v = *f.volume;
    const uint32_t dims[3] = {uint32_t(v.nx), uint32_t(v.ny), uint32_t(v.nz)};
    const uint32_t swap = packSwap(f.view.swap);
    const uint32_t begin = 1;
    write(kMemCtrlDims, reinterpret_cast<const uint8_t*>(dims), 12);
    write(kMemCtrlSwap, reinterpret_cast<const uint8_t*>(&swap), 4);
    write(kMemCtrlBegin, reinterpret_cast<const uint8_t*>(&begin), 4);
    const size_t row = size_t(v.nx);
    for (size_t i = 0; i < v.voxels.size(); i += row) write(kMemData + i, &v.voxels[i], unsigned(row));
  }
}

}  // namespace vr::machine
