// A node's end-of-run summary (the JSON line it prints) written to a file too, for the launcher.
#pragma once

#include <string>

namespace ntvarm {

/// Writes `json` and a newline to `path`; throws std::runtime_error when the file cannot be written.
void write_summary_file(const std::string& path, const std::string& json);

}  // namespace ntvarm
