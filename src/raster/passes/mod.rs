//! Host side of each pass: which kernel, how many workgroups, which timestamp. One module
//! per kernel in shaders/, in frame order.

pub mod binning;
pub mod raster;
pub mod setup;
pub mod shade;
pub mod vertex;

use super::constants::LINEAR_GROUP_SIZE;

/// Most workgroups a dispatch may have along x (the minimum every device supports).
const MAX_GROUPS_X: u32 = 65_535;

/// Workgroups for a one-dimensional launch of `items` invocations, split over x and y
/// (the kernels rebuild the linear index with `linear_invocation_index()`).
pub fn linear_groups(items: u32) -> [u32; 3] {
    let groups = items.div_ceil(LINEAR_GROUP_SIZE);
    if groups <= MAX_GROUPS_X {
        [groups, 1, 1]
    } else {
        [MAX_GROUPS_X, groups.div_ceil(MAX_GROUPS_X), 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_groups_cover_every_item() {
        for items in [0u32, 1, 63, 64, 65, 4_194_240, 4_194_241, 50_000_000] {
            let [x, y, _] = linear_groups(items);
            assert!(u64::from(x) * u64::from(y) * u64::from(LINEAR_GROUP_SIZE) >= u64::from(items));
            assert!(x <= MAX_GROUPS_X);
        }
    }
}
