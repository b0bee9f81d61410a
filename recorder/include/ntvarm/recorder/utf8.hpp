// Text from the wire as valid UTF-8: a string field of a recorded sample holds whatever bytes its writer
// put there, and a CSV or JSON file of them must still be valid UTF-8.
#pragma once

#include <string>
#include <string_view>

namespace ntvarm::recorder {

/// `text` with every byte that is not part of a well-formed UTF-8 sequence (RFC 3629: no overlong forms,
/// no surrogates, nothing above U+10FFFF) replaced by U+FFFD.
std::string valid_utf8(std::string_view text);

}  // namespace ntvarm::recorder
