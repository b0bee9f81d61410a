// One CSV line built in a reused buffer, numbers as printf's "%.<precision>g" writes them (what an ostream
// of that precision writes), without the locale and stream machinery of operator<< on the per-step path.
// The plant's, the controller's and the estimator's per-step logs are written with it.
#pragma once

#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>

namespace ntvarm::node {

class CsvLine {
 public:
  /// `precision`: significant digits of a floating-point cell (12 for plant.csv and estimates.csv, 17 for
  /// commands.csv, which must give every double back exactly).
  explicit CsvLine(int precision) : precision_(precision) {}

  void clear() {
    text_.clear();
    cells_ = 0;
  }
  void cell(std::uint64_t v) {
    comma();
    char buf[24];
    text_.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
  }
  void cell(double v) {
    comma();
    char buf[32];
    text_.append(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision_).ptr);
  }
  /// A text cell, as is (the caller keeps commas and line breaks out of it).
  void cell(std::string_view v) {
    comma();
    text_.append(v.data(), v.size());
  }
  /// A cell with nothing in it: the line keeps its columns when a value is missing.
  void empty_cell() { comma(); }
  void end_line() { text_.push_back('\n'); }
  const std::string& text() const { return text_; }

 private:
  void comma() {
    if (cells_++ > 0) text_.push_back(',');
  }
  std::string text_;
  int precision_;
  std::size_t cells_ = 0;
};

}  // namespace ntvarm::node
