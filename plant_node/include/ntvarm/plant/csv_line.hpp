// One CSV line built in a reused buffer with the precision the plant log always had (printf "%.12g"),
// without the locale and stream machinery of operator<< on the per-step path.
#pragma once

#include <charconv>
#include <cstdint>
#include <string>

namespace ntvarm::plant {

class CsvLine {
 public:
  void clear() { text_.clear(); }
  void cell(std::uint64_t v) {
    comma();
    char buf[24];
    text_.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
  }
  void cell(double v) {
    comma();
    char buf[32];
    text_.append(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 12).ptr);
  }
  void end_line() { text_.push_back('\n'); }
  const std::string& text() const { return text_; }

 private:
  void comma() {
    if (!text_.empty()) text_.push_back(',');
  }
  std::string text_;
};

}  // namespace ntvarm::plant
