//! Arbitrary bytes into the STL reader: errors are fine; panics, and successful
//! parses that break the mesh invariants, are bugs.

#![no_main]

use libfuzzer_sys::fuzz_target;

include!("common_check.rs");

fuzz_target!(|data: &[u8]| {
    if let Ok((raw, _warnings)) = tileshade::scene::formats::stl::parse_stl(data, "fuzz.stl") {
        check_raw(&raw);
    }
});
