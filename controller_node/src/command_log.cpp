#include "ntvarm/controller/command_log.hpp"

#include <charconv>
#include <stdexcept>
#include <type_traits>

namespace ntvarm::controller {

CommandLog::CommandLog(const std::string& path, std::size_t dof) : out_(path), dof_(dof) {
  if (!out_) throw std::runtime_error("cannot create the command log '" + path + "'");
  out_ << "step,sim_time,controller,flags";
  for (std::size_t i = 0; i < dof; ++i) out_ << ",tau" << i;
  for (std::size_t i = 0; i < dof; ++i) out_ << ",q" << i;
  out_ << "\n";
}

// Numbers as an ostream with precision 17 writes them (%.17g), through to_chars: one line per step, so
// the stream's locale-aware formatting was most of the controller's own time.
void CommandLog::write(std::uint64_t step, double sim_time, const std::string& controller,
                       std::uint32_t flags, const Eigen::VectorXd& tau,
                       const Eigen::Ref<const Eigen::VectorXd>& q) {
  line_.clear();
  const auto number = [&](auto v) {
    char buf[32];
    std::to_chars_result r{};
    if constexpr (std::is_floating_point_v<decltype(v)>) {
      r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
    } else {
      r = std::to_chars(buf, buf + sizeof buf, v);
    }
    line_.append(buf, r.ptr);
  };
  number(step);
  line_ += ',';
  number(sim_time);
  line_ += ',';
  line_ += controller;
  line_ += ',';
  number(flags);
  for (Eigen::Index i = 0; i < tau.size(); ++i) {
    line_ += ',';
    number(tau(i));
  }
  // A state of the wrong size leaves its fields empty, so every line has the same columns.
  const bool q_fits = q.size() == static_cast<Eigen::Index>(dof_);
  for (std::size_t i = 0; i < dof_; ++i) {
    line_ += ',';
    if (q_fits) number(q(static_cast<Eigen::Index>(i)));
  }
  line_ += '\n';
  out_.write(line_.data(), static_cast<std::streamsize>(line_.size()));
}

}  // namespace ntvarm::controller
