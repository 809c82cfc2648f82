// Numbers as text, the same way everywhere qpole writes one for a reader
// (messages, CSV cells, figure data): locale-free and round-trip exact.
#ifndef QPOLE_CORE_FORMAT_H_
#define QPOLE_CORE_FORMAT_H_

#include <string>

namespace qpole {

// Shortest decimal form that reads back as exactly `value` (std::to_chars,
// so no locale); "nan", "inf" and "-inf" for non-finite values.
std::string FormatNumber(double value);

}  // namespace qpole

#endif  // QPOLE_CORE_FORMAT_H_
