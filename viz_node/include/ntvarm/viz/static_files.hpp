// The live page's files (viz_node/web), read once at start and served by name: only the files found in
// that folder at start, never a path built from the request.
#pragma once

#include <map>
#include <string>

#include "ntvarm/viz/ws_server.hpp"

namespace ntvarm::viz {

class StaticFiles {
 public:
  // Reads every regular file directly in `dir` (throws std::runtime_error when it is not a folder).
  explicit StaticFiles(const std::string& dir);

  // Adds a generated file (the robot description).
  void add(const std::string& name, std::string content_type, std::string body);
  // "/" is index.html; a query string is ignored; anything else unknown is 404.
  HttpResponse get(const std::string& resource) const;

 private:
  std::map<std::string, HttpResponse> files_;  // by name without the leading '/'
};

std::string content_type_of(const std::string& name);

}  // namespace ntvarm::viz
