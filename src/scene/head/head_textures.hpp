// The built-in head's textures, painted from the same shape functions the mesh is built
// from: an sRGB albedo over the atlas, the 8-bit kernel-size map, and the eyes' albedo.
#pragma once

#include "scene/scene.hpp"

namespace skin::head {

// Skin tone with low-frequency variation (no regular pattern), redder lips, cheeks, nose tip
// and ears, brows, a lash line and short hair above the hairline.
Image paintSkinAlbedo(int size);
// 128 = the fitted kernel (1x); up to 255 (2x) on the thin, translucent ears, and larger on
// the nose tip and alae, as the paper's kernel-size map is.
Image paintKernelSizeMap(int size);
// Sclera, iris and pupil, as a function of the angle from the eye's forward pole (the eye's
// UVs are the azimuthal-equidistant projection about that pole).
Image paintEyeAlbedo(int size);

}  // namespace skin::head
