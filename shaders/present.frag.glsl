#version 330 core
// Shows a linear-radiance image on the window with the sRGB curve, clamped as the image
// files the renderer writes are.
in vec2 texCoord;
uniform sampler2D image;
uniform bool flipY;  // images uploaded top row first
out vec4 fragColor;
vec3 srgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
void main() {
    vec2 st = flipY ? vec2(texCoord.x, 1.0 - texCoord.y) : texCoord;
    fragColor = vec4(srgb(texture(image, st).rgb), 1.0);
}
