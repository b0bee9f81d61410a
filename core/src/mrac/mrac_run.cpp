#include "ntvarm/mrac/mrac_run.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ntvarm::mrac {

bool MracRun::has_column(std::string_view column_name) const {
  return std::find(column_names.begin(), column_names.end(), column_name) != column_names.end();
}

const std::vector<double>& MracRun::column(std::string_view column_name) const {
  const auto it = std::find(column_names.begin(), column_names.end(), column_name);
  if (it == column_names.end()) {
    throw std::out_of_range("MracRun '" + name + "': no column named '" + std::string(column_name) + "'");
  }
  return columns[static_cast<std::size_t>(it - column_names.begin())];
}

void evaluate_summary(MracRun& run, const std::vector<std::string>& error_columns,
                      const std::vector<std::string>& model_columns) {
  MracSummary& s = run.summary;
  const std::vector<double>& time = run.column("time");
  s.max_abs_error = 0.0;
  s.max_abs_error_whole_run = 0.0;
  s.max_abs_model_output = 0.0;
  double model_sum = 0.0;
  std::size_t model_count = 0;
  for (const std::string& c : error_columns) {
    const std::vector<double>& e = run.column(c);
    for (std::size_t k = 0; k < e.size(); ++k) {
      s.max_abs_error_whole_run = std::max(s.max_abs_error_whole_run, std::abs(e[k]));
      if (time[k] >= s.transient_end) s.max_abs_error = std::max(s.max_abs_error, std::abs(e[k]));
    }
  }
  for (const std::string& c : model_columns) {
    const std::vector<double>& y = run.column(c);
    for (std::size_t k = 0; k < y.size(); ++k) {
      if (time[k] >= s.transient_end) {
        s.max_abs_model_output = std::max(s.max_abs_model_output, std::abs(y[k]));
        model_sum += std::abs(y[k]);
        ++model_count;
      }
    }
  }
  s.mean_abs_model_output = model_count > 0 ? model_sum / static_cast<double>(model_count) : 0.0;
  const bool reached_judged_window = !time.empty() && time.back() >= s.transient_end;
  s.claim_holds = !s.diverged && reached_judged_window && s.max_abs_error <= s.claimed_bound;
}

}  // namespace ntvarm::mrac
