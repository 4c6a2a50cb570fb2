#pragma once
// Robust losses chosen by name, so that a config key or a flag swaps them.
//
// Ceres applies a loss rho(s) to the squared norm s = |r|^2 of a whole
// residual block. Our photometric blocks hold one residual per pattern pixel,
// so the scale given here is per pixel: MakeLoss(name, scale, n) builds the
// Ceres loss with parameter a = scale * sqrt(n), which puts the kink of the
// loss where a block whose n pixels all have |r_m| = scale sits. With DSO's
// 8-pixel pattern and Huber scale 9 (intensity units), a = 9 * sqrt(8) = 25.5.
#include <ceres/loss_function.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace pdlvo {

// Huber's loss, rho(s) = s for s <= a^2 and 2 a sqrt(s) - a^2 beyond, with
// the arithmetic of ceres::HuberLoss (which is final). MakeLoss("huber")
// gives this class so that the square-root batch can see through the
// virtual call and evaluate the loss inline for every member.
class HuberLoss final : public ceres::LossFunction {
 public:
  explicit HuberLoss(double a) : a_(a), b_(a * a) {}
  void Evaluate(double s, double rho[3]) const override { Rho(s, rho); }

  void Rho(double s, double rho[3]) const {
    if (s > b_) {
      const double r = std::sqrt(s);
      rho[0] = 2.0 * a_ * r - b_;
      rho[1] = std::max(std::numeric_limits<double>::min(), a_ / r);
      rho[2] = -rho[1] / (2.0 * s);
    } else {
      rho[0] = s;
      rho[1] = 1.0;
      rho[2] = 0.0;
    }
  }

 private:
  double a_;
  double b_;  // a^2
};

// The names MakeLoss accepts: huber, cauchy, tukey, soft_l1, arctan, trivial.
const std::vector<std::string>& LossNames();

// Raises InputError (listing the valid names) for an unknown name, and for a
// scale that is not positive and finite (trivial ignores the scale).
std::unique_ptr<ceres::LossFunction> MakeLoss(const std::string& name, double scale_per_residual,
                                              int residuals_per_block = 1);

}  // namespace pdlvo
