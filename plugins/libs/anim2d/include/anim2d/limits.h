#pragma once

// The most a 2D animation may ask for (docs/2d-animation.md, "Limits"), checked before
// anything is allocated. Image sizes are the engine's own limits (engine::checkImageSize).

namespace anim2d {

inline constexpr int kMaxFrames = 10000;         // frames one sprite animation or morph writes
inline constexpr int kMaxFeatureLines = 1024;    // line pairs of a morph: the cost per pixel grows with them
inline constexpr int kMaxLayers = 256;           // sprite layers of one animation
inline constexpr int kMaxSheetFrames = 65536;    // cells of one sprite sheet (grid or atlas)
inline constexpr int kMaxKeys = 10000;           // placement keys of one layer

}  // namespace anim2d
