#include "factors/loss_factory.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/errors.h"

namespace pdlvo {
namespace {

void ExpectSameLoss(const ceres::LossFunction& a, const ceres::LossFunction& b) {
  for (double s : {0.0, 0.5, 10.0, 300.0, 650.0, 5000.0, 1e5}) {
    double ra[3], rb[3];
    a.Evaluate(s, ra);
    b.Evaluate(s, rb);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(ra[k], rb[k], 1e-12 * std::max(1.0, std::abs(rb[k]))) << "s " << s;
  }
}

TEST(LossFactory, EachNameGivesTheLossItSays) {
  const double a = 9.0 * std::sqrt(8.0);  // per-pixel scale 9 over 8 pixels
  ExpectSameLoss(*MakeLoss("huber", 9.0, 8), ceres::HuberLoss(a));
  ExpectSameLoss(*MakeLoss("cauchy", 9.0, 8), ceres::CauchyLoss(a));
  ExpectSameLoss(*MakeLoss("tukey", 9.0, 8), ceres::TukeyLoss(a));
  ExpectSameLoss(*MakeLoss("soft_l1", 9.0, 8), ceres::SoftLOneLoss(a));
  ExpectSameLoss(*MakeLoss("arctan", 9.0, 8), ceres::ArctanLoss(a));
  ExpectSameLoss(*MakeLoss("trivial", 9.0, 8), ceres::TrivialLoss());
  ExpectSameLoss(*MakeLoss("huber", 2.0), ceres::HuberLoss(2.0));
}

TEST(LossFactory, HuberKinkSitsWhereEveryPixelHasTheScale) {
  const auto loss = MakeLoss("huber", 9.0, 8);
  double rho[3];
  const double at_kink = 8 * 81.0;
  loss->Evaluate(at_kink * 0.999, rho);
  EXPECT_NEAR(rho[1], 1.0, 1e-12);  // quadratic region
  loss->Evaluate(at_kink * 1.001, rho);
  EXPECT_LT(rho[1], 1.0);  // linear region
}

TEST(LossFactory, UnknownNamesAndBadScalesFailClearly) {
  try {
    MakeLoss("hubber", 9.0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("unknown loss 'hubber'"), std::string::npos);
    for (const std::string& name : LossNames()) EXPECT_NE(message.find(name), std::string::npos) << name;
  }
  EXPECT_THROW(MakeLoss("huber", 0.0), InputError);
  EXPECT_THROW(MakeLoss("cauchy", -1.0), InputError);
  EXPECT_THROW(MakeLoss("huber", NAN), InputError);
  EXPECT_NO_THROW(MakeLoss("trivial", 0.0));
}

}  // namespace
}  // namespace pdlvo
