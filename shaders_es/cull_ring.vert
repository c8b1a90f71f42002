#version 300 es
// The dilation ring as static geometry: one quad per run of ring texels in a light-map row,
// positions already in clip space. At window depth 0, like every texel the cull pass keeps.
precision highp float;

in vec2 a_position;

void main() {
  gl_Position = vec4(a_position, -1.0, 1.0);
}
