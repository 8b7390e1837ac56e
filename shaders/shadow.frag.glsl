#version 330 core
// Shadow maps keep depth only.
void main() {}
