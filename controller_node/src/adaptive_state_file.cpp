#include "ntvarm/controller/adaptive_state_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace ntvarm::controller {

Eigen::VectorXd read_adaptive_state(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read " + path);
  std::vector<double> values;
  std::string line;
  for (int row = 1; std::getline(in, line); ++row) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    // Only what a number is written with: stod would also take "inf", "nan", hex and leading blanks.
    const bool text = std::all_of(line.begin(), line.end(), [](char c) {
      return std::isdigit(static_cast<unsigned char>(c)) || std::strchr("+-.eE ", c) != nullptr;
    });
    std::size_t used = 0;
    double v = 0.0;
    if (text) {
      try {
        v = std::stod(line, &used);
      } catch (const std::exception&) {
        used = 0;
      }
    }
    if (!text || used == 0 || line.find_first_not_of(' ', used) != std::string::npos || !std::isfinite(v)) {
      throw std::invalid_argument(
          path + ":" + std::to_string(row) +
          ": not a saved adaptive state (one finite number a line, the controller_state.txt of a run)");
    }
    values.push_back(v);
    if (values.size() > kMaxAdaptiveStateValues) throw std::invalid_argument(path + ": too many values");
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

}  // namespace ntvarm::controller
