// SPDX-License-Identifier: MIT
#include "coupling/base/parameter_error.h"

#include <sstream>

namespace ratchet {

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

} // namespace ratchet
