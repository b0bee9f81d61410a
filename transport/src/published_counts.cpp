#include "ntvarm/transport/published_counts.hpp"

#include <sstream>

namespace ntvarm::transport {

PublishedCounts& PublishedCounts::add(const WriterBase& writer) {
  by_topic_[writer.topic_name()] += writer.written();
  return *this;
}

std::string PublishedCounts::to_json() const {
  std::ostringstream os;
  os << "{";
  bool first = true;
  for (const auto& [topic, count] : by_topic_) {
    os << (first ? "" : ", ") << "\"";
    for (const char c : topic) {
      if (c == '"' || c == '\\') os << '\\';
      os << c;
    }
    os << "\": " << count;
    first = false;
  }
  os << "}";
  return os.str();
}

}  // namespace ntvarm::transport
