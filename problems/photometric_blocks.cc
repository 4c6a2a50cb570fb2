#include "problems/photometric_blocks.h"

namespace pdlvo {

BlockForm ParseBlockForm(const std::string& name) {
  if (name == "analytic") return BlockForm::kAnalytic;
  if (name == "autodiff") return BlockForm::kAutomatic;
  CHECK(name == "batch") << "block form must be analytic, autodiff or batch, not " << name;
  return BlockForm::kSquareRootBatch;
}

const char* BlockFormName(BlockForm form) {
  switch (form) {
    case BlockForm::kAnalytic:
      return "analytic";
    case BlockForm::kAutomatic:
      return "autodiff";
    case BlockForm::kSquareRootBatch:
      return "batch";
  }
  return "?";
}

BrightnessMode ParseBrightnessMode(const std::string& name) {
  if (name == "estimated") return BrightnessMode::kEstimated;
  CHECK(name == "fixed") << "brightness must be estimated or fixed, not " << name;
  return BrightnessMode::kFixed;
}

std::vector<std::vector<cv::Mat1b>> RigMaskPyramids(const Rig& rig, int num_levels) {
  std::vector<std::vector<cv::Mat1b>> out(rig.num_cameras());
  for (int c = 0; c < rig.num_cameras(); ++c) {
    if (!rig.cameras[c].mask.empty()) out[c] = BuildMaskPyramid(rig.cameras[c].mask, num_levels);
  }
  return out;
}

std::vector<CameraView> MakeViews(const Rig& rig, const std::vector<ImagePyramid>& pyramids,
                                  const std::vector<std::vector<cv::Mat1b>>& masks,
                                  const std::vector<Eigen::Isometry3d>& T_cam_body, const std::vector<int>& in_use,
                                  int level) {
  CHECK_EQ(static_cast<int>(pyramids.size()), rig.num_cameras());
  CHECK_EQ(static_cast<int>(T_cam_body.size()), rig.num_cameras());
  std::vector<CameraView> views(rig.num_cameras());
  for (int c : in_use) {
    CameraView& view = views[c];
    view.intrinsics0 = rig.cameras[c].intrinsics;
    view.intrinsics = view.intrinsics0.AtLevel(level);
    view.T_cam_body = T_cam_body[c];
    if (pyramids[c].num_levels() <= level) continue;
    view.image = ImageSampler(pyramids[c].level(level));
    if (c < static_cast<int>(masks.size()) && static_cast<int>(masks[c].size()) > level) {
      view.mask = &masks[c][level];
      CHECK(view.mask->cols == view.image.width() && view.mask->rows == view.image.height())
          << "camera " << c << ": mask and image sizes differ at level " << level;
    }
    view.available = true;
  }
  return views;
}

}  // namespace pdlvo
