#version 460
// Fragment stage of the graphics backend with RGBA8 and triangle-id outputs. The body is
// graphics_frag.glsl.
#extension GL_GOOGLE_include_directive : require
#include "graphics_frag.glsl"
