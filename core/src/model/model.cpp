#include "ntvarm/model/model.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ntvarm {

Eigen::Matrix<double, 10, 1> inertial_parameters(const RigidBodyInertia& inertia) {
  const Mat3 i = inertia.inertia_origin();
  const Vec3 first_moment = inertia.mass * inertia.com;
  Eigen::Matrix<double, 10, 1> p;
  p << inertia.mass, first_moment.x(), first_moment.y(), first_moment.z(), i(0, 0), i(0, 1), i(1, 1), i(0, 2),
      i(1, 2), i(2, 2);
  return p;
}

RigidBodyInertia inertia_from_parameters(const Eigen::Matrix<double, 10, 1>& p) {
  RigidBodyInertia r;
  r.mass = p(0);
  r.com = r.mass != 0.0 ? Vec3(Vec3(p(1), p(2), p(3)) / r.mass) : Vec3(Vec3::Zero());
  Mat3 origin;
  origin << p(4), p(5), p(7), p(5), p(6), p(8), p(7), p(8), p(9);
  r.inertia_com = origin - r.mass * (r.com.squaredNorm() * Mat3::Identity() - r.com * r.com.transpose());
  return r;
}

Eigen::VectorXd inertial_parameters(const Model& model) {
  Eigen::VectorXd p(kParametersPerLink * static_cast<Eigen::Index>(model.dof()));
  for (std::size_t i = 0; i < model.dof(); ++i) {
    p.segment<10>(10 * static_cast<Eigen::Index>(i)) = inertial_parameters(model.links[i].inertia);
  }
  return p;
}

Model with_inertial_parameters(Model model, const Eigen::VectorXd& parameters) {
  if (parameters.size() != kParametersPerLink * static_cast<Eigen::Index>(model.dof())) {
    throw std::invalid_argument("with_inertial_parameters: expected " +
                                std::to_string(kParametersPerLink * model.dof()) + " parameters, got " +
                                std::to_string(parameters.size()));
  }
  for (std::size_t i = 0; i < model.dof(); ++i) {
    model.links[i].inertia =
        inertia_from_parameters(parameters.segment<10>(10 * static_cast<Eigen::Index>(i)));
  }
  return model;
}

namespace {

[[noreturn]] void fail(const std::string& source, const Link& link, const std::string& field,
                       const std::string& what) {
  std::ostringstream os;
  os << source << ": link '" << link.name << "': " << field << ": " << what;
  throw std::invalid_argument(os.str());
}

}  // namespace

void subtree_ends(const Model& model, std::vector<int>& out) {
  const std::size_t n = model.dof();
  if (out.size() != n) out.resize(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<int>(i) + 1;
  for (std::size_t i = n; i-- > 0;) {
    const int p = model.parent(i);
    if (p >= 0 && p < static_cast<int>(i)) {
      out[static_cast<std::size_t>(p)] = std::max(out[static_cast<std::size_t>(p)], out[i]);
    }
  }
}

double triangle_violation(const RigidBodyInertia& inertia) {
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia.inertia_com, Eigen::EigenvaluesOnly);
  const Vec3 ev = eig.eigenvalues();
  return std::max(0.0, ev(2) - ev(0) - ev(1));
}

void validate(const Model& model, const std::string& source, bool allow_triangle_violation) {
  if (model.links.empty()) {
    throw std::invalid_argument(source + ": model '" + model.name + "' has no moving links");
  }
  if (!model.gravity.allFinite()) {
    throw std::invalid_argument(source + ": gravity is not finite");
  }
  // Depth-first order: the parent of link i is the base, link i-1 or one of link i-1's ancestors (so that
  // every subtree is a contiguous range, which the recursions rely on).
  for (std::size_t i = 0; i < model.dof(); ++i) {
    const int p = model.links[i].parent;
    if (p != kPreviousLink && (p < kBaseParent || p >= static_cast<int>(i))) {
      fail(source, model.links[i], "parent",
           "index " + std::to_string(p) + " must be below the link's own index " + std::to_string(i));
    }
    int a = static_cast<int>(i) - 1;
    const int parent = model.parent(i);
    while (a != parent && a >= 0) a = model.parent(static_cast<std::size_t>(a));
    if (a != parent) {
      fail(source, model.links[i], "parent",
           "links are not in depth-first order (parent " + std::to_string(parent) +
               " is not an ancestor of link " + std::to_string(i - 1) + ")");
    }
  }
  for (const Link& link : model.links) {
    const RigidBodyInertia& in = link.inertia;
    if (!std::isfinite(in.mass) || in.mass <= 0.0) {
      fail(source, link, "mass", "must be positive and finite, got " + std::to_string(in.mass));
    }
    if (!in.com.allFinite()) fail(source, link, "origin (centre of mass)", "not finite");
    if (!in.inertia_com.allFinite()) fail(source, link, "inertia", "not finite");
    if ((in.inertia_com - in.inertia_com.transpose()).norm() > 1e-12 * (1.0 + in.inertia_com.norm())) {
      fail(source, link, "inertia", "not symmetric");
    }
    // A point mass (zero rotational inertia about the centre of mass) is allowed: the thesis's arm is one.
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(in.inertia_com);
    const Vec3 ev = eig.eigenvalues();
    const double scale = std::max(1.0, ev.cwiseAbs().maxCoeff());
    if (ev.minCoeff() < -1e-12 * scale) {
      fail(source, link, "inertia",
           "not positive semi-definite (smallest principal moment " + std::to_string(ev.minCoeff()) + ")");
    }
    if (!allow_triangle_violation && ev(0) + ev(1) < ev(2) - 1e-9 * scale) {
      std::ostringstream what;
      what << "principal moments violate the triangle inequality (I3 - I1 - I2 = " << ev(2) - ev(0) - ev(1)
           << " kg m^2)";
      fail(source, link, "inertia", what.str());
    }
    if (!link.axis.allFinite() || std::abs(link.axis.norm() - 1.0) > 1e-9) {
      fail(source, link, "axis", "must be a unit vector");
    }
    if (!link.placement.rotation.allFinite() || !link.placement.translation.allFinite()) {
      fail(source, link, "origin", "not finite");
    }
  }
}

}  // namespace ntvarm
