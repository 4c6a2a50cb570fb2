#include "factors/loss_factory.h"

#include <cmath>

#include "common/errors.h"

namespace pdlvo {

const std::vector<std::string>& LossNames() {
  static const std::vector<std::string> names = {"huber", "cauchy", "tukey", "soft_l1", "arctan", "trivial"};
  return names;
}

std::unique_ptr<ceres::LossFunction> MakeLoss(const std::string& name, double scale_per_residual,
                                              int residuals_per_block) {
  if (name == "trivial") return std::make_unique<ceres::TrivialLoss>();
  if (!(scale_per_residual > 0.0) || !std::isfinite(scale_per_residual))
    throw InputError("loss '" + name + "': scale must be positive and finite, got " +
                     std::to_string(scale_per_residual));
  if (residuals_per_block < 1) throw InputError("loss '" + name + "': a block needs at least one residual");
  const double a = scale_per_residual * std::sqrt(static_cast<double>(residuals_per_block));
  if (name == "huber") return std::make_unique<HuberLoss>(a);
  if (name == "cauchy") return std::make_unique<ceres::CauchyLoss>(a);
  if (name == "tukey") return std::make_unique<ceres::TukeyLoss>(a);
  if (name == "soft_l1") return std::make_unique<ceres::SoftLOneLoss>(a);
  if (name == "arctan") return std::make_unique<ceres::ArctanLoss>(a);
  std::string valid;
  for (const std::string& n : LossNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError("unknown loss '" + name + "' (valid: " + valid + ")");
}

}  // namespace pdlvo
