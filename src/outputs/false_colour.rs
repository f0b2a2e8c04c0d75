//! A fixed colour per id, so that neighbouring triangles or objects are told apart in an
//! id PNG: the same id always gets the same colour (no palette depends on the image).

/// RGB of `id`: a 32-bit integer hash (murmur3's finaliser) with each channel lifted into
/// [64, 255], so no id is black (the background of id images).
pub fn id_colour(id: u32) -> [u8; 3] {
    let mut h = id;
    h ^= h >> 16;
    h = h.wrapping_mul(0x85eb_ca6b);
    h ^= h >> 13;
    h = h.wrapping_mul(0xc2b2_ae35);
    h ^= h >> 16;
    let lift = |byte: u32| (64 + (byte & 0xFF) * 191 / 255) as u8;
    [lift(h), lift(h >> 8), lift(h >> 16)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_are_fixed_bright_and_differ() {
        assert_eq!(id_colour(7), id_colour(7));
        assert!((0..1000).all(|i| id_colour(i).iter().all(|&c| c >= 64)));
        let distinct: std::collections::HashSet<_> = (0..1000).map(id_colour).collect();
        assert!(distinct.len() > 990, "{}", distinct.len());
    }
}
