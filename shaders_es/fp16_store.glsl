// Shared by irradiance.frag, poisson_blur.frag and copy_tap.frag (inlined by
// cmake/embed_shaders.py): what a pass writes to the light map when it is RGBA16F
// (LIGHT_MAP_HALF_FLOAT). Some drivers (llvmpipe among them) truncate when storing to a
// half-float target, so a value a rounding error below an fp16 number loses a whole fp16 step
// per pass and a constant light map darkens over many passes. Rounding to the nearest fp16 here
// makes the store exact. Clamped to the largest half first: GLES does not promise that a store
// saturates rather than writing +Inf.
vec4 storable(vec4 v) {
#ifdef LIGHT_MAP_HALF_FLOAT
  v = min(v, vec4(65504.0));
  return vec4(unpackHalf2x16(packHalf2x16(v.rg)), unpackHalf2x16(packHalf2x16(v.ba)));
#else
  return v;
#endif
}
