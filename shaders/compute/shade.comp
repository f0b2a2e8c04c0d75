#version 460
// Shade: one workgroup per tile, one invocation per column of it walking the tile's rows
// (with what every pixel reads alike read once, group_uniforms.glsl), doing work only where the
// visibility buffer holds a triangle. By default the workgroups are the active tiles of
// bin_scan's list (the same indirect dispatch as raster; the host has filled the image with
// the background, so empty tiles cost nothing); with FRAME_SHADE_ALL_TILES every tile of the
// image. (llvmpipe runs the branches of a SIMD row under a mask rather than skipping them, so
// a pixel nobody covers costs as much as a lit one when it shares a row with one: launching
// only the active tiles is what makes empty image area free.) Perspective-correct (or
// affine) barycentrics of the original triangle from its clip coordinates (docs/RULES.md
// §6), then flat / Gouraud / Phong, depth cue, clamp → RGBA8 (shade_pixel.glsl). A one-chunk
// frame whose visibility nobody reads does this work in raster (SPEC_SHADE_IN_RASTER) and does
// not launch shade.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_shuffle : require
#extension GL_EXT_control_flow_attributes : require
#include "common.glsl"

#include "group_uniforms.glsl"   // what every pixel reads alike, read once per tile
#include "lighting.glsl"
#include "surface.glsl"
#include "geometry_out.glsl"

// One invocation per column of the tile, walking its rows.
layout(local_size_x = TILE_SIZE) in;

#include "shade_pixel.glsl"

void main() {
    read_group_uniforms();
    uvec2 tile_xy;
    if ((params.frame_flags & FRAME_SHADE_ALL_TILES) != 0u) {
        tile_xy = gl_WorkGroupID.xy;
    } else {
        if (!active_tile_of_group(linear_workgroup_index(), tile_xy)) {
            return;
        }
    }
    uint px = tile_xy.x * TILE_SIZE + gl_LocalInvocationID.x;
    uint py0 = tile_xy.y * TILE_SIZE;
    // Rows of the tile inside the image (the last tile row may be cut by the image edge).
    uint rows = min(TILE_SIZE, params.height - py0);
    // The colours go to the pixels' places in the image.
    shade_tile_column(px, py0, rows, px < params.width, py0 * params.width + px, params.width);
    if (stored_colours_unset() != 0u) {
        atomicAdd(counters[COUNTER_PIXELS_COVERED], 0u);   // never: see stored_colours
    }
}

uvec2 tile_row_key(uint px, uint py0, uint ly) {
    return texelFetch(visibility_texels, int((py0 + ly) * params.width + px)).xy;
}
