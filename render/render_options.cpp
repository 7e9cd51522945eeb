// RenderOptions::IsValid (renderer.h), apart from the OSMesa renderer itself.
#include "retractbench/common/validate.h"
#include "retractbench/render/renderer.h"

namespace rb {
namespace {

bool Colour(std::string* why, const std::string& field, const Eigen::Vector3f& rgb) {
  return valid::That(why, rgb.allFinite() && rgb.minCoeff() >= 0 && rgb.maxCoeff() <= 1, field,
                     "linear RGB in [0, 1] each, got " + valid::Shown(rgb.x()) + " " +
                         valid::Shown(rgb.y()) + " " + valid::Shown(rgb.z()));
}

}  // namespace

bool RenderOptions::IsValid(std::string* why) const {
  return Colour(why, "kidney_rgb", kidney_rgb) && Colour(why, "tumour_rgb", tumour_rgb) &&
         Colour(why, "fat_rgb", fat_rgb) && Colour(why, "tool_rgb", tool_rgb) &&
         Colour(why, "background_rgb", background_rgb) &&
         valid::InRange(why, "ambient", ambient, 0.0f, 1.0f) &&
         valid::InRange(why, "tumour_ambient", tumour_ambient, 0.0f, 1.0f) &&
         valid::That(why, std::isfinite(fat_thickness) && fat_thickness <= 0.1, "fat_thickness",
                     "a number <= 0.1 m (< 0: the scene's), got " + valid::Shown(fat_thickness)) &&
         valid::InRange(why, "kidney_slices", kidney_slices, 3, 4096) &&
         valid::InRange(why, "kidney_stacks", kidney_stacks, 2, 4096) &&
         valid::InRange(why, "tumour_slices", tumour_slices, 3, 4096) &&
         valid::InRange(why, "tumour_stacks", tumour_stacks, 2, 4096) &&
         valid::Positive(why, "tool_radius", tool_radius, 0.1);
}

}  // namespace rb
