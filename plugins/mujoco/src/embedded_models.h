// The MJCF models compiled into the library: each models/*.xml becomes a generated source
// (cmake/embed_model.cmake), so that making a task reads no file at run time.
#pragma once

#include <string_view>

namespace mofb::mujoco::models {

struct EmbeddedModel {
  const char* file_name;  // its name in MuJoCo's virtual file system, e.g. "hopper.xml"
  std::string_view mjcf;  // the XML text
};

extern const EmbeddedModel kHopper;       // models/hopper.xml
extern const EmbeddedModel kHalfCheetah;  // models/half_cheetah.xml

}  // namespace mofb::mujoco::models
