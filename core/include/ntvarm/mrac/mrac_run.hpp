// The result of one closed-loop MRAC simulation: named time series plus a summary judged against a claim.
//
// Columns are plain std::vector<double> of equal length, the first one always "time". SISO runs carry
// "y_plant", "y_model", "error" (= y_plant - y_model), "control", "reference" and one column per applied
// controller parameter; multivariable runs index the vector signals ("y_plant_0", ...).
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace ntvarm::mrac {

struct MracSummary {
  std::string claim;           // the thesis's statement being checked, in words
  double transient_end = 0.0;  // [s] errors before this time are not judged
  double max_abs_error = 0.0;  // max |e| over t >= transient_end (max norm for vector errors)
  double max_abs_error_whole_run = 0.0;
  double max_abs_model_output = 0.0;                               // max |y_m| over t >= transient_end
  double mean_abs_model_output = 0.0;                              // mean |y_m| over t >= transient_end
  double claimed_bound = std::numeric_limits<double>::infinity();  // the |e| bound the claim states
  bool claim_holds = false;  // no divergence and max_abs_error <= claimed_bound
  bool diverged = false;     // the state left the divergence limit or became non-finite
  double divergence_time = std::numeric_limits<double>::quiet_NaN();
};

struct MracRun {
  std::string name;
  std::vector<std::string> column_names;
  std::vector<std::vector<double>> columns;
  MracSummary summary;

  std::size_t size() const { return columns.empty() ? 0 : columns.front().size(); }
  bool has_column(std::string_view column_name) const;
  /// Throws std::out_of_range naming the column if it does not exist.
  const std::vector<double>& column(std::string_view column_name) const;
};

/// Fills max_abs_error, max_abs_error_whole_run, max/mean_abs_model_output from the given error and model
/// columns (vector signals: the max over all given columns), and claim_holds from claimed_bound and diverged.
/// Requires transient_end, claimed_bound, diverged to be set. Throws std::out_of_range for unknown columns.
void evaluate_summary(MracRun& run, const std::vector<std::string>& error_columns,
                      const std::vector<std::string>& model_columns);

}  // namespace ntvarm::mrac
