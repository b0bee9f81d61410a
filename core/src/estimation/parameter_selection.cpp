#include "ntvarm/estimation/parameter_selection.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ntvarm {

namespace {

void check_links(int links) {
  if (links < 1) {
    throw std::invalid_argument("ParameterSelection: need at least one link, got " + std::to_string(links));
  }
}

}  // namespace

ParameterSelection::ParameterSelection(std::vector<int> columns, int links)
    : columns_(std::move(columns)), links_(links) {
  check_links(links);
  if (columns_.empty()) throw std::invalid_argument("ParameterSelection: no column selected");
  std::vector<bool> used(static_cast<std::size_t>(10 * links), false);
  for (int c : columns_) {
    if (c < 0 || c >= 10 * links) {
      throw std::invalid_argument("ParameterSelection: column " + std::to_string(c) + " out of range [0, " +
                                  std::to_string(10 * links) + ")");
    }
    if (used[static_cast<std::size_t>(c)]) {
      throw std::invalid_argument("ParameterSelection: column " + std::to_string(c) + " selected twice");
    }
    used[static_cast<std::size_t>(c)] = true;
  }
  for (int c = 0; c < 10 * links; ++c) {
    if (!used[static_cast<std::size_t>(c)]) unselected_.push_back(c);
  }
}

ParameterSelection ParameterSelection::all(int links) {
  check_links(links);
  std::vector<int> columns(static_cast<std::size_t>(10 * links));
  for (int c = 0; c < 10 * links; ++c) columns[static_cast<std::size_t>(c)] = c;
  return ParameterSelection(std::move(columns), links);
}

ParameterSelection ParameterSelection::planar(int links) {
  check_links(links);
  std::vector<int> columns;
  for (int k = 0; k < links; ++k) {
    for (int c : {9, 0, 1, 2}) columns.push_back(10 * k + c);
  }
  return ParameterSelection(std::move(columns), links);
}

ParameterSelection ParameterSelection::from_columns(std::vector<int> columns, int links) {
  return ParameterSelection(std::move(columns), links);
}

Eigen::MatrixXd ParameterSelection::select_columns(
    const Eigen::Ref<const Eigen::MatrixXd>& full_regressor) const {
  if (full_regressor.cols() != full_size()) {
    throw std::invalid_argument("ParameterSelection: regressor has " + std::to_string(full_regressor.cols()) +
                                " columns, expected " + std::to_string(full_size()));
  }
  Eigen::MatrixXd out(full_regressor.rows(), size());
  for (Eigen::Index j = 0; j < size(); ++j)
    out.col(j) = full_regressor.col(columns_[static_cast<std::size_t>(j)]);
  return out;
}

Eigen::VectorXd ParameterSelection::select(const Eigen::Ref<const Eigen::VectorXd>& full) const {
  if (full.size() != full_size()) {
    throw std::invalid_argument("ParameterSelection: parameter vector has " + std::to_string(full.size()) +
                                " entries, expected " + std::to_string(full_size()));
  }
  Eigen::VectorXd out(size());
  for (Eigen::Index j = 0; j < size(); ++j) out(j) = full(columns_[static_cast<std::size_t>(j)]);
  return out;
}

Eigen::VectorXd ParameterSelection::insert(const Eigen::Ref<const Eigen::VectorXd>& reduced,
                                           Eigen::VectorXd full) const {
  if (reduced.size() != size() || full.size() != full_size()) {
    throw std::invalid_argument("ParameterSelection::insert: sizes " + std::to_string(reduced.size()) +
                                " and " + std::to_string(full.size()) + ", expected " +
                                std::to_string(size()) + " and " + std::to_string(full_size()));
  }
  for (Eigen::Index j = 0; j < size(); ++j) full(columns_[static_cast<std::size_t>(j)]) = reduced(j);
  return full;
}

Eigen::VectorXd ParameterSelection::unselected_contribution(
    const Eigen::Ref<const Eigen::MatrixXd>& full_regressor,
    const Eigen::Ref<const Eigen::VectorXd>& full) const {
  if (full_regressor.cols() != full_size() || full.size() != full_size()) {
    throw std::invalid_argument("ParameterSelection::unselected_contribution: wrong sizes");
  }
  Eigen::VectorXd out = Eigen::VectorXd::Zero(full_regressor.rows());
  for (int c : unselected_) out += full_regressor.col(c) * full(c);
  return out;
}

}  // namespace ntvarm
