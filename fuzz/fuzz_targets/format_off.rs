//! Arbitrary bytes into the OFF reader: errors are fine; panics, and successful
//! parses that break the mesh invariants, are bugs.

#![no_main]

use libfuzzer_sys::fuzz_target;

include!("common_check.rs");

fuzz_target!(|data: &[u8]| {
    if let Ok((raw, _warnings)) = tileshade::scene::formats::off::parse_off(data, "fuzz.off") {
        check_raw(&raw);
    }
});
