#version 300 es
// Measurement only (`skinrender bench`, reference --visibility gpu): the shadow map's depth
// copied into an RGBA8 target so it can be read back, which GLES 3 does not allow for depth
// textures. The 24-bit depth is split over three bytes, low byte first; no filtering (texelFetch
// of the stored values, the comparison is done by whoever reads them).
precision highp float;
precision highp int;

uniform highp sampler2D u_depth;  // compare mode NONE while this pass runs

out vec4 o_packed;

void main() {
  float depth = texelFetch(u_depth, ivec2(gl_FragCoord.xy), 0).r;
  // min(): 16777215.5 rounds to 2^24 in single precision, which would wrap the cleared 1.0 to 0.
  uint bits = min(uint(clamp(depth, 0.0, 1.0) * 16777215.0 + 0.5), 16777215u);
  o_packed = vec4(float(bits & 255u), float((bits >> 8u) & 255u), float((bits >> 16u) & 255u),
                  255.0) / 255.0;
}
