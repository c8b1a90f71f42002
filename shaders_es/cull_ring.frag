#version 300 es
// Depth only: the quads' coverage is the mask; colour writes are off.
precision mediump float;

out vec4 o_unused;

void main() {
  o_unused = vec4(0.0);
}
