//! Arbitrary bytes into the PLY reader: errors are fine; panics, and successful
//! parses that break the mesh invariants, are bugs.

#![no_main]

use libfuzzer_sys::fuzz_target;

include!("common_check.rs");

fuzz_target!(|data: &[u8]| {
    if let Ok((raw, _warnings)) = tileshade::scene::formats::ply::parse_ply(data, "fuzz.ply") {
        check_raw(&raw);
    }
});
