#include "ntvarm/estimation/physical_consistency.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ntvarm {

namespace {

using Matrix4 = Eigen::Matrix4d;
using Matrix2c = Eigen::Matrix2cd;

// theta = [m, hx, hy, hz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz] -> J = [[tr(I)/2 - I, h], [h^T, m]].
Matrix4 pseudo_inertia(const Eigen::Matrix<double, 10, 1>& t) {
  Eigen::Matrix3d inertia;
  inertia << t(4), t(5), t(7), t(5), t(6), t(8), t(7), t(8), t(9);
  Matrix4 j = Matrix4::Zero();
  j.topLeftCorner<3, 3>() = 0.5 * inertia.trace() * Eigen::Matrix3d::Identity() - inertia;
  j.block<3, 1>(0, 3) = t.segment<3>(1);
  j.block<1, 3>(3, 0) = t.segment<3>(1).transpose();
  j(3, 3) = t(0);
  return j;
}

Eigen::Matrix<double, 10, 1> from_pseudo_inertia(const Matrix4& j) {
  const Eigen::Matrix3d s = j.topLeftCorner<3, 3>();
  const Eigen::Matrix3d inertia = s.trace() * Eigen::Matrix3d::Identity() - s;
  Eigen::Matrix<double, 10, 1> t;
  t << j(3, 3), j(0, 3), j(1, 3), j(2, 3), inertia(0, 0), inertia(0, 1), inertia(1, 1), inertia(0, 2),
      inertia(1, 2), inertia(2, 2);
  return t;
}

// [Izz, m, hx, hy] -> [[Izz, hx + i hy], [hx - i hy, m]].
Matrix2c planar_matrix(double izz, double m, double hx, double hy) {
  Matrix2c a;
  a << izz, std::complex<double>(hx, hy), std::complex<double>(hx, -hy), m;
  return a;
}

template <class MatrixType>
MatrixType clamp_eigenvalues(const MatrixType& a, double floor) {
  Eigen::SelfAdjointEigenSolver<MatrixType> eig(a);
  const auto clamped = eig.eigenvalues().cwiseMax(floor);
  return eig.eigenvectors() * clamped.asDiagonal() * eig.eigenvectors().adjoint();
}

}  // namespace

PhysicalConsistencyProjection::PhysicalConsistencyProjection(const ParameterSelection& selection,
                                                             double eigenvalue_floor)
    : size_(selection.size()), floor_(eigenvalue_floor) {
  if (!(eigenvalue_floor >= 0.0) || !std::isfinite(eigenvalue_floor)) {
    throw std::invalid_argument("PhysicalConsistencyProjection: eigenvalue floor must be finite and >= 0");
  }
  const auto& columns = selection.columns();
  for (int link = 0; link < selection.links(); ++link) {
    std::vector<Eigen::Index> where(10, -1);
    int count = 0;
    for (std::size_t j = 0; j < columns.size(); ++j) {
      if (columns[j] / 10 == link) {
        where[static_cast<std::size_t>(columns[j] % 10)] = static_cast<Eigen::Index>(j);
        ++count;
      }
    }
    if (count == 0) continue;
    Block block;
    if (count == 10) {
      block.positions = where;
    } else if (count == 4 && where[9] >= 0 && where[0] >= 0 && where[1] >= 0 && where[2] >= 0) {
      block.planar = true;
      block.positions = {where[9], where[0], where[1], where[2]};
    } else {
      throw std::invalid_argument(
          "PhysicalConsistencyProjection: link " + std::to_string(link) + " has " + std::to_string(count) +
          " selected parameters; projection needs all 10 or exactly [Izz, m, mcx, mcy]");
    }
    blocks_.push_back(std::move(block));
  }
}

Eigen::VectorXd PhysicalConsistencyProjection::project(
    const Eigen::Ref<const Eigen::VectorXd>& reduced) const {
  if (reduced.size() != size_) {
    throw std::invalid_argument("PhysicalConsistencyProjection::project: " + std::to_string(reduced.size()) +
                                " parameters, expected " + std::to_string(size_));
  }
  if (!reduced.allFinite())
    throw std::invalid_argument("PhysicalConsistencyProjection::project: non-finite input");
  Eigen::VectorXd out = reduced;
  for (const Block& b : blocks_) {
    const auto& p = b.positions;
    if (b.planar) {
      const Matrix2c a = clamp_eigenvalues(planar_matrix(out(p[0]), out(p[1]), out(p[2]), out(p[3])), floor_);
      out(p[0]) = a(0, 0).real();
      out(p[1]) = a(1, 1).real();
      out(p[2]) = a(0, 1).real();
      out(p[3]) = a(0, 1).imag();
    } else {
      Eigen::Matrix<double, 10, 1> t;
      for (int k = 0; k < 10; ++k) t(k) = out(p[static_cast<std::size_t>(k)]);
      t = from_pseudo_inertia(clamp_eigenvalues(pseudo_inertia(t), floor_));
      for (int k = 0; k < 10; ++k) out(p[static_cast<std::size_t>(k)]) = t(k);
    }
  }
  return out;
}

double PhysicalConsistencyProjection::consistency_margin(
    const Eigen::Ref<const Eigen::VectorXd>& reduced) const {
  if (reduced.size() != size_) {
    throw std::invalid_argument("PhysicalConsistencyProjection::consistency_margin: wrong size");
  }
  double margin = std::numeric_limits<double>::infinity();
  for (const Block& b : blocks_) {
    const auto& p = b.positions;
    if (b.planar) {
      Eigen::SelfAdjointEigenSolver<Matrix2c> eig(
          planar_matrix(reduced(p[0]), reduced(p[1]), reduced(p[2]), reduced(p[3])), Eigen::EigenvaluesOnly);
      margin = std::min(margin, eig.eigenvalues().minCoeff());
    } else {
      Eigen::Matrix<double, 10, 1> t;
      for (int k = 0; k < 10; ++k) t(k) = reduced(p[static_cast<std::size_t>(k)]);
      Eigen::SelfAdjointEigenSolver<Matrix4> eig(pseudo_inertia(t), Eigen::EigenvaluesOnly);
      margin = std::min(margin, eig.eigenvalues().minCoeff());
    }
  }
  return margin;
}

bool PhysicalConsistencyProjection::is_consistent(const Eigen::Ref<const Eigen::VectorXd>& reduced) const {
  // Rounding of the eigen-decomposition: a few ulps of the parameters' magnitude.
  const double slack =
      64.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, reduced.cwiseAbs().maxCoeff());
  return consistency_margin(reduced) >= floor_ - slack;
}

}  // namespace ntvarm
