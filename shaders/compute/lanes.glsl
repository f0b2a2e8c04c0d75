// Reductions over the lanes of a subgroup whose lanes are all active (included by raster.comp
// and shade_pixel.glsl; the including kernel enables the subgroup shuffle, ballot and
// arithmetic extensions). On a subgroup of TILE_SIZE = 8 lanes (llvmpipe on a 256-bit CPU)
// each is three exchanges between lanes, each a vector permute there, where llvmpipe compiles
// subgroupMin/Max to a loop over the lanes through memory and a ballot to a loop over them.
#ifndef LANES_GLSL
#define LANES_GLSL

// The largest v of the subgroup's lanes.
uint lanes_max(uint v) {
    if (gl_SubgroupSize == TILE_SIZE && TILE_SIZE == 8u) {
        v = max(v, subgroupShuffleXor(v, 1u));
        v = max(v, subgroupShuffleXor(v, 2u));
        return max(v, subgroupShuffleXor(v, 4u));
    }
    return subgroupMax(v);
}

// The smallest v of the subgroup's lanes: complementing reverses the order of uints, so it is
// the complement of the largest complement.
uint lanes_min(uint v) {
    return ~lanes_max(~v);
}

#endif
