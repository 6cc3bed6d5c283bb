#include "reconplan/trajectory/bspline.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/SparseLU>

#include "reconplan/util/error.h"

namespace reconplan {
namespace {

// The degree+1 non-zero basis functions N_{span-p..span, p}(u) (The NURBS Book, A2.2).
void basis_functions(int span, double u, int p, const std::vector<double>& knots, std::vector<double>& n) {
  n.assign(static_cast<std::size_t>(p) + 1, 0.0);
  std::vector<double> left(static_cast<std::size_t>(p) + 1), right(static_cast<std::size_t>(p) + 1);
  n[0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knots[span + 1 - j];
    right[j] = knots[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double denominator = right[r + 1] + left[j - r];
      const double temp = denominator != 0.0 ? n[r] / denominator : 0.0;
      n[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    n[j] = saved;
  }
}

}  // namespace

BSplineCurve::BSplineCurve(int degree, std::vector<double> knots, Eigen::MatrixXd control_points)
    : degree_(degree), knots_(std::move(knots)), control_points_(std::move(control_points)) {
  if (degree_ < 1 || static_cast<Eigen::Index>(knots_.size()) != control_points_.rows() + degree_ + 1) {
    throw Error("BSplineCurve: inconsistent degree, knots and control points (a programming error)");
  }
}

int BSplineCurve::find_span(double u) const {
  const int n = static_cast<int>(control_points_.rows()) - 1;
  if (u >= knots_[n + 1]) return n;
  if (u <= knots_[degree_]) return degree_;
  // Last span with knots[span] <= u < knots[span + 1].
  auto it = std::upper_bound(knots_.begin() + degree_, knots_.begin() + n + 2, u);
  return static_cast<int>(it - knots_.begin()) - 1;
}

Eigen::VectorXd BSplineCurve::evaluate(double u) const {
  u = std::clamp(u, 0.0, 1.0);
  const int span = find_span(u);
  std::vector<double> n;
  basis_functions(span, u, degree_, knots_, n);
  Eigen::VectorXd point = Eigen::VectorXd::Zero(control_points_.cols());
  for (int j = 0; j <= degree_; ++j) point += n[j] * control_points_.row(span - degree_ + j).transpose();
  return point;
}

SplineInterpolation interpolate_bspline(const Eigen::MatrixXd& points, int degree, int position_dims) {
  const Eigen::Index count = points.rows();
  if (count < 2) throw Error("interpolate_bspline: at least two points are needed, got " + std::to_string(count));
  const int p = static_cast<int>(std::min<Eigen::Index>(degree, count - 1));
  // Chord-length parameters.
  std::vector<double> parameters(static_cast<std::size_t>(count), 0.0);
  double total = 0.0;
  for (Eigen::Index k = 1; k < count; ++k) {
    const double chord = (points.row(k).head(position_dims) - points.row(k - 1).head(position_dims)).norm();
    if (!(chord > 0.0)) {
      throw Error("interpolate_bspline: data points " + std::to_string(k - 1) + " and " + std::to_string(k) +
                  " coincide (a programming error: duplicates must be removed first)");
    }
    total += chord;
    parameters[static_cast<std::size_t>(k)] = total;
  }
  for (double& u : parameters) u /= total;
  parameters.back() = 1.0;

  // Knots by averaging: clamped ends, interior knots the mean of p consecutive parameters.
  const int n = static_cast<int>(count) - 1;
  std::vector<double> knots(static_cast<std::size_t>(n + p + 2), 0.0);
  for (int j = 0; j <= p; ++j) knots[static_cast<std::size_t>(n + 1 + j)] = 1.0;
  for (int j = 1; j <= n - p; ++j) {
    double sum = 0.0;
    for (int i = j; i < j + p; ++i) sum += parameters[static_cast<std::size_t>(i)];
    knots[static_cast<std::size_t>(j + p)] = sum / p;
  }

  // The banded system N(ū_k) · P = Q.
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(count) * static_cast<std::size_t>(p + 1));
  std::vector<double> basis;
  for (int k = 0; k <= n; ++k) {
    const double u = parameters[static_cast<std::size_t>(k)];
    int span;
    if (k == n) {
      span = n;
    } else {
      auto it = std::upper_bound(knots.begin() + p, knots.begin() + n + 2, u);
      span = static_cast<int>(it - knots.begin()) - 1;
    }
    basis_functions(span, u, p, knots, basis);
    for (int j = 0; j <= p; ++j) {
      if (basis[j] != 0.0) triplets.emplace_back(k, span - p + j, basis[j]);
    }
  }
  Eigen::SparseMatrix<double> matrix(count, count);
  matrix.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
  solver.compute(matrix);
  if (solver.info() != Eigen::Success) {
    throw Error("interpolate_bspline: the interpolation system is singular (a programming error)");
  }
  Eigen::MatrixXd control = solver.solve(points);
  if (solver.info() != Eigen::Success || !control.allFinite()) {
    throw Error("interpolate_bspline: solving the interpolation system failed");
  }
  return {BSplineCurve(p, std::move(knots), std::move(control)), std::move(parameters)};
}

}  // namespace reconplan
