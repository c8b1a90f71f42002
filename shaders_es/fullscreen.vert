#version 300 es
// One triangle that covers the viewport; drawn with no vertex attributes.
precision highp float;

void main() {
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  // Window depth 0: with depth test EQUAL, only texels in the cull mask are shaded.
  gl_Position = vec4(corner * 2.0 - 1.0, -1.0, 1.0);
}
