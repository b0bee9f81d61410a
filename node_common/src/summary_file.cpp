#include "ntvarm/node/summary_file.hpp"

#include <fstream>
#include <stdexcept>

namespace ntvarm {

void write_summary_file(const std::string& path, const std::string& json) {
  std::ofstream out(path);
  out << json << "\n";
  out.close();
  if (!out) throw std::runtime_error("cannot write the summary file '" + path + "'");
}

}  // namespace ntvarm
