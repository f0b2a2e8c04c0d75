#version 460
// Fragment stage of the graphics backend with RGBA8, triangle-id and unquantized-colour
// outputs. The body is graphics_frag.glsl.
#extension GL_GOOGLE_include_directive : require
#define GRAPHICS_KEEP_LINEAR
#include "graphics_frag.glsl"
