#include "common/config/schema.hpp"

#include <cmath>
#include <sstream>

namespace forcelink::config {

std::string Range::describe() const {
  std::ostringstream s;
  const bool lo = std::isfinite(min), hi = std::isfinite(max);
  if (lo && hi)
    s << "between " << min << (min_exclusive ? " (exclusive)" : "") << " and " << max;
  else if (lo)
    s << (min_exclusive ? "> " : ">= ") << min;
  else if (hi)
    s << "<= " << max;
  else
    s << "finite";
  return s.str();
}

}  // namespace forcelink::config
