#include "core/format.h"

#include <array>
#include <charconv>
#include <cmath>

#include "core/error.h"

namespace qpole {

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::array<char, 32> buffer;
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  QPOLE_CHECK(result.ec == std::errc());
  return std::string(buffer.data(), result.ptr);
}

}  // namespace qpole
