// The four engines behind one call: golden (float reference), arch (bit-accurate functional
// model), cycle (SystemC, array level), rtl (SystemC, one module per PE).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "model/formats.h"
#include "model/view.h"
#include "stimuli/image.h"
#include "stimuli/render_params.h"
#include "stimuli/volume.h"

namespace vr {

enum class Engine { Golden, Arch, Cycle, Rtl };

Engine parseEngine(const std::string& name);  // InputError for an unknown name
const char* engineName(Engine e);
// NotBuiltError for an engine (or a VCD request) this build cannot do yet: said before any
// work, so that nothing is written.
void checkEngineBuilt(Engine e, bool wantVcd);
// Render one frame; engine counters go into stats.
Image renderFrame(Engine e, const Volume& vol, const ViewDecomposition& view, const RenderParams& p,
                  const Formats& formats, nlohmann::ordered_json& stats,
                  const std::string& vcdPath = "");

}  // namespace vr
