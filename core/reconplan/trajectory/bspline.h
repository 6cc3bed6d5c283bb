#pragma once
// Global B-spline curve interpolation (Piegl & Tiller, The NURBS Book, §9.2.1; Shene's lecture
// notes "Global Curve Interpolation"), as §4.4 of Smith et al. 2018: the curve passes through
// every data point, with parameters by the chord-length method and knots by averaging. The data
// may have more dimensions than the position (yaw and pitch ride along); parameters are computed
// from the first `position_dims` coordinates.
#include <vector>

#include <Eigen/Core>

namespace reconplan {

class BSplineCurve {
 public:
  BSplineCurve() = default;
  BSplineCurve(int degree, std::vector<double> knots, Eigen::MatrixXd control_points);

  int degree() const { return degree_; }
  const std::vector<double>& knots() const { return knots_; }
  /// One control point per row.
  const Eigen::MatrixXd& control_points() const { return control_points_; }
  int dimensions() const { return static_cast<int>(control_points_.cols()); }

  /// The point at parameter u in [0, 1] (clamped).
  Eigen::VectorXd evaluate(double u) const;

 private:
  int find_span(double u) const;
  int degree_ = 0;
  std::vector<double> knots_;
  Eigen::MatrixXd control_points_;
};

struct SplineInterpolation {
  BSplineCurve curve;
  std::vector<double> parameters;  ///< the parameter of each data point, increasing, 0 … 1
};

/// Interpolates the rows of `points` (at least two, consecutive rows distinct in the first
/// `position_dims` coordinates) with a curve of degree min(degree, rows − 1). Throws Error for
/// fewer than two points or coincident consecutive points.
SplineInterpolation interpolate_bspline(const Eigen::MatrixXd& points, int degree = 3, int position_dims = 3);

}  // namespace reconplan
