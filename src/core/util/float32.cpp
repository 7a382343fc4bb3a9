#include "core/util/float32.h"

namespace mofb::core {

double round_to_float32(double x) { return static_cast<double>(static_cast<float>(x)); }

}  // namespace mofb::core
