//! The SPIR-V of every shader in `shaders/`, compiled by build.rs, which also generates the
//! table of module names: a module is named by its file name (`vertex.comp`,
//! `graphics.vert`), plus a variant suffix where build.rs builds a file twice
//! (`setup_clip.comp.f64`).

use crate::error::{Error, Result};

include!(concat!(env!("OUT_DIR"), "/spirv_table.rs"));

/// The SPIR-V bytes (little-endian words) of module `name`.
pub fn spirv(name: &str) -> Result<&'static [u8]> {
    SPIRV_TABLE
        .iter()
        .find(|(module, _)| *module == name)
        .map(|(_, bytes)| *bytes)
        .ok_or_else(|| Error::internal(format!("no shader module named {name}")))
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_module_is_a_whole_number_of_words() {
        assert!(super::SPIRV_TABLE.len() >= 11);
        for (name, bytes) in super::SPIRV_TABLE {
            assert!(!bytes.is_empty() && bytes.len() % 4 == 0, "{name}");
        }
        assert!(super::spirv("vertex.comp").is_ok());
        assert!(super::spirv("nonexistent.comp").is_err());
    }
}
