#include "ntvarm/viz/static_files.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ntvarm::viz {

namespace fs = std::filesystem;

std::string content_type_of(const std::string& name) {
  const std::string ext = fs::path(name).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".urdf" || ext == ".xml") return "application/xml";
  if (ext == ".svg") return "image/svg+xml";
  return "application/octet-stream";
}

StaticFiles::StaticFiles(const std::string& dir) {
  if (!fs::is_directory(dir)) throw std::runtime_error("web folder '" + dir + "' not found");
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::ostringstream body;
    body << in.rdbuf();
    const std::string name = entry.path().filename().string();
    files_[name] = HttpResponse{200, content_type_of(name), body.str()};
  }
}

void StaticFiles::add(const std::string& name, std::string content_type, std::string body) {
  files_[name] = HttpResponse{200, std::move(content_type), std::move(body)};
}

HttpResponse StaticFiles::get(const std::string& resource) const {
  std::string name = resource.substr(0, resource.find('?'));
  if (!name.empty() && name.front() == '/') name.erase(0, 1);
  if (name.empty()) name = "index.html";
  const auto it = files_.find(name);
  return it != files_.end() ? it->second : HttpResponse{};
}

}  // namespace ntvarm::viz
