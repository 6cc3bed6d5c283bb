#include <gtest/gtest.h>

#include "reconplan/trajectory/bspline.h"
#include "reconplan/util/error.h"

namespace reconplan {
namespace {

TEST(BSpline, InterpolatesEveryDataPointWithChordLengthParameters) {
  Eigen::MatrixXd points(6, 5);
  points << 0, 0, 10, 0, -90,   //
      10, 0, 12, 90, -60,        //
      20, 5, 15, 180, -45,       //
      25, 20, 15, 270, -30,      //
      10, 30, 20, 300, -90,      //
      0, 20, 10, 360, -80;
  const auto fit = interpolate_bspline(points, 3, 3);
  ASSERT_EQ(fit.parameters.size(), 6u);
  EXPECT_EQ(fit.curve.degree(), 3);
  EXPECT_DOUBLE_EQ(fit.parameters.front(), 0.0);
  EXPECT_DOUBLE_EQ(fit.parameters.back(), 1.0);
  double total = 0.0;
  std::vector<double> chords;
  for (int k = 1; k < 6; ++k) chords.push_back((points.row(k).head<3>() - points.row(k - 1).head<3>()).norm());
  for (double c : chords) total += c;
  double acc = 0.0;
  for (int k = 0; k < 6; ++k) {
    if (k > 0) acc += chords[k - 1];
    EXPECT_NEAR(fit.parameters[k], acc / total, 1e-12);
    const Eigen::VectorXd p = fit.curve.evaluate(fit.parameters[k]);
    EXPECT_LT((p - points.row(k).transpose()).norm(), 1e-9) << "data point " << k;
  }
  // Clamped ends; knots by averaging (Shene): u_{j+p} = mean of p consecutive parameters.
  const auto& knots = fit.curve.knots();
  ASSERT_EQ(knots.size(), 10u);
  for (int j = 0; j < 4; ++j) {
    EXPECT_DOUBLE_EQ(knots[j], 0.0);
    EXPECT_DOUBLE_EQ(knots[6 + j], 1.0);
  }
  EXPECT_NEAR(knots[4], (fit.parameters[1] + fit.parameters[2] + fit.parameters[3]) / 3.0, 1e-12);
  EXPECT_NEAR(knots[5], (fit.parameters[2] + fit.parameters[3] + fit.parameters[4]) / 3.0, 1e-12);
}

TEST(BSpline, CollinearDataGivesAStraightCurve) {
  Eigen::MatrixXd points(5, 3);
  for (int k = 0; k < 5; ++k) points.row(k) << 3.0 * k * k, 0.0, 20.0;  // uneven spacing on a line
  const auto fit = interpolate_bspline(points, 3, 3);
  for (int i = 0; i <= 100; ++i) {
    const Eigen::VectorXd p = fit.curve.evaluate(i / 100.0);
    EXPECT_NEAR(p.y(), 0.0, 1e-9);
    EXPECT_NEAR(p.z(), 20.0, 1e-9);
    EXPECT_GE(p.x(), -1e-9);
    EXPECT_LE(p.x(), 48.0 + 1e-9);
  }
}

TEST(BSpline, TwoAndThreePointsLowerTheDegree) {
  Eigen::MatrixXd two(2, 3);
  two << 0, 0, 0, 10, 0, 0;
  const auto line = interpolate_bspline(two, 3, 3);
  EXPECT_EQ(line.curve.degree(), 1);
  EXPECT_NEAR(line.curve.evaluate(0.3).x(), 3.0, 1e-12);
  Eigen::MatrixXd three(3, 3);
  three << 0, 0, 0, 10, 10, 0, 20, 0, 0;
  EXPECT_EQ(interpolate_bspline(three, 3, 3).curve.degree(), 2);
}

TEST(BSpline, RejectsDegenerateInput) {
  Eigen::MatrixXd one(1, 3);
  one << 1, 2, 3;
  EXPECT_THROW(interpolate_bspline(one), Error);
  Eigen::MatrixXd duplicate(3, 3);
  duplicate << 0, 0, 0, 0, 0, 0, 1, 0, 0;
  EXPECT_THROW(interpolate_bspline(duplicate), Error);
}

}  // namespace
}  // namespace reconplan
