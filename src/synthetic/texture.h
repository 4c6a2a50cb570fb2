#pragma once
// Procedural albedo textures with natural image statistics: multi-scale
// structure, sharp edges, no visible tiling, deterministic from the material's
// seed. Every texture is band-limited by the footprint: detail finer than the
// footprint of a camera pixel on the surface fades out instead of aliasing.
#include <Eigen/Core>

#include "synthetic/material.h"

namespace pdlvo::synthetic {

// Albedo in [0, 1] at surface coordinates uv (metres, in the surface's own
// frame: u horizontal along the surface, v up, or along/lateral on the
// ground). footprint_m is the size of one pixel on the surface (0: full detail).
double Albedo(const Material& material, const Eigen::Vector2d& uv, double footprint_m);

}  // namespace pdlvo::synthetic
