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

#include <memory>
#include <string>
#include <vector>

namespace pdlvo {

// The names MakeLoss accepts: huber, cauchy, tukey, soft_l1, arctan, trivial.
const std::vector<std::string>& LossNames();

// Raises InputError (listing the valid names) for an unknown name, and for a
// scale that is not positive and finite (trivial ignores the scale).
std::unique_ptr<ceres::LossFunction> MakeLoss(const std::string& name, double scale_per_residual,
                                              int residuals_per_block = 1);

}  // namespace pdlvo
