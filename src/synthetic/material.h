#pragma once
// Surface materials of the synthetic world. Albedo textures are procedural
// (texture.h); the material says which texture and how light interacts.
#include <cstdint>

namespace pdlvo::synthetic {

enum class TextureKind : uint8_t {
  kAsphalt,       // fine grain, cracks, patches
  kRoadMarking,   // bright paint on asphalt (uv: along, lateral in metres)
  kGrass,         // high-frequency mottled
  kBrick,         // brick courses with mortar lines
  kConcrete,      // smooth, low-contrast stains
  kWindowFacade,  // wall with a grid of window panes and frames
  kDoor,          // panels and a handle on a wall
  kSign,          // high-contrast glyph blocks
  kCarBody,       // uniform paint with a window band
  kBark,          // vertical streaks
  kFoliage,       // blobs of leaves
  kMetal,         // poles: uniform with faint banding
  kBlank,         // deliberately low texture (blank wall)
  kIndoorWall,    // painted wall with posters and skirting
  kFloorTile,     // tile grid
  kCeiling,       // ceiling panels
};

struct Material {
  TextureKind texture = TextureKind::kConcrete;
  uint32_t seed = 0;            // varies the texture between surfaces
  float albedo = 0.5f;          // mean reflectance in [0, 1]
  float contrast = 1.0f;        // scales the texture's variation around the mean
  float specular = 0.0f;        // 0 = Lambertian; > 0 adds a view-dependent highlight
  float emission = 0.0f;        // self-lit radiance (lamps); saturates cameras
  float lidar_reflectivity = 0.3f;  // LiDAR intensity in [0, 1]
};

}  // namespace pdlvo::synthetic
