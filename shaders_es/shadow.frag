#version 300 es
// Depth only; the fixed-function depth write is the output.
precision mediump float;

void main() {}
