#version 300 es
// Writes white where the cull mask (depth 0) lets a texture-space pass through: read back by
// tests and --dump-dir to see what culling kept.
precision mediump float;

out vec4 o_color;

void main() { o_color = vec4(1.0); }
