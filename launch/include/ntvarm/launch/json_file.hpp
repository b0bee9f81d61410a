// A JSON file a node or run wrote (a summary): its value, or null when it is missing or does not parse (a
// node killed before it wrote it), so the caller reports what is there.
#pragma once

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace ntvarm::launch {

inline nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

}  // namespace ntvarm::launch
