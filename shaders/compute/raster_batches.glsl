// How raster's workgroups find their batches of RASTER_TILES_PER_GROUP active tiles (included by
// bin_scan.comp, which sizes raster's dispatch, and raster.comp, which walks it: the two must
// agree). Needs GL_KHR_shader_subgroup_basic.
#ifndef RASTER_BATCHES_GLSL
#define RASTER_BATCHES_GLSL

// Batches taken from a counter (src/raster/constants.rs, SPEC_GRAB_RASTER_BATCHES).
layout(constant_id = SPEC_GRAB_RASTER_BATCHES) const bool GRAB_RASTER_BATCHES = false;

// Whether raster's workgroups take batch after batch from COUNTER_RASTER_NEXT_BATCH (where one
// subgroup holds the whole workgroup, so that one atomic serves it), rather than workgroup g
// taking batch g.
bool raster_grabs_batches() {
    return GRAB_RASTER_BATCHES && gl_SubgroupSize >= TILE_SIZE;
}

// Batches of the active-tile list of `active_tiles` tiles.
uint raster_tile_batches(uint active_tiles) {
    return (active_tiles + RASTER_TILES_PER_GROUP - 1u) / RASTER_TILES_PER_GROUP;
}

#endif
