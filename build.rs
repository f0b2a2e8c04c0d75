//! Compiles every `shaders/**/*.comp` (and `*.vert`/`*.frag`) to SPIR-V in OUT_DIR with
//! glslang, resolving `#include "x.glsl"` next to the including file, then in
//! `shaders/common/`. A compile error fails the build with the compiler's `file:line: message`.
//! Also writes `$OUT_DIR/spirv_table.rs`, the table of every module (`"vertex.comp"`,
//! `"setup_clip.comp.f64"`, `"graphics.vert"`, …) → its SPIR-V, which `src/shaders.rs` includes.

use glslang::{
    include::{IncludeHandler, IncludeResult, IncludeType},
    Compiler, CompilerOptions, ShaderInput, ShaderSource, ShaderStage, SourceLanguage,
    SpirvVersion, Target, VulkanVersion,
};
use std::fs;
use std::path::{Path, PathBuf};

#[allow(dead_code)]
mod constants {
    include!("src/raster/constants.rs");
}

/// Resolves an include in the folder of the file being compiled, then in `shaders/common/`.
struct ShaderDirIncluder {
    dirs: [PathBuf; 2],
}

impl IncludeHandler for ShaderDirIncluder {
    fn include(
        &mut self,
        _ty: IncludeType,
        header_name: &str,
        _includer_name: &str,
        _include_depth: usize,
    ) -> Option<IncludeResult> {
        let data = self
            .dirs
            .iter()
            .find_map(|dir| fs::read_to_string(dir.join(header_name)).ok())?;
        Some(IncludeResult {
            name: header_name.to_string(),
            data,
        })
    }
}

fn stage_of(path: &Path) -> Option<ShaderStage> {
    match path.extension()?.to_str()? {
        "comp" => Some(ShaderStage::Compute),
        "vert" => Some(ShaderStage::Vertex),
        "frag" => Some(ShaderStage::Fragment),
        _ => None,
    }
}

/// Extra builds of a shader with one more `#define`: (file name, variant suffix, define).
/// The variant lands in `$OUT_DIR/<file>.<suffix>.spv`.
const VARIANTS: &[(&str, &str, &str)] = &[("setup_clip.comp", "f64", "CLIP_F64")];

fn compile(
    compiler: &Compiler,
    common_dir: &Path,
    path: &Path,
    stage: ShaderStage,
    extra_define: Option<&str>,
) -> Result<Vec<u32>, String> {
    let text = fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let source = ShaderSource::from(text);
    let options = CompilerOptions {
        source_language: SourceLanguage::GLSL,
        target: Target::Vulkan {
            version: VulkanVersion::Vulkan1_2,
            spirv_version: SpirvVersion::SPIRV1_5,
        },
        version_profile: None,
        messages: glslang::ShaderMessage::DEFAULT,
    };
    let own_dir = path.parent().unwrap_or(common_dir).to_path_buf();
    let mut includer = ShaderDirIncluder {
        dirs: [own_dir, common_dir.to_path_buf()],
    };
    let named: Vec<(&str, String)> = constants::GLSL_DEFINES
        .iter()
        .map(|(name, v)| (*name, format!("{v}u")))
        .chain(
            constants::GLSL_LAYOUT_IDS
                .iter()
                .map(|(name, v)| (*name, v.to_string())),
        )
        .collect();
    let mut defines: Vec<(&str, Option<&str>)> = named
        .iter()
        .map(|(name, value)| (*name, Some(value.as_str())))
        .collect();
    if let Some(name) = extra_define {
        defines.push((name, Some("1")));
    }
    let input = ShaderInput::new(
        &source,
        stage,
        &options,
        Some(&defines[..]),
        Some(&mut includer),
    )
    .map_err(|e| format!("{}: {e}", path.display()))?;
    let shader = compiler
        .create_shader(input)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    shader
        .compile()
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// glslang names the main source "0"; put the file's path there so errors read `file:line`.
fn with_file_names(message: &str, path: &Path) -> String {
    message.replace("ERROR: 0:", &format!("ERROR: {}:", path.display()))
}

/// Every file below `dir`, sorted, so the build is the same whatever the directory order.
fn files_below(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(d) = pending.pop() {
        println!("cargo:rerun-if-changed={}", d.display());
        for entry in fs::read_dir(&d)
            .expect("shader folders are readable")
            .flatten()
        {
            let path = entry.path();
            if path.is_dir() {
                pending.push(path);
            } else {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}

/// `$OUT_DIR/spirv_table.rs`: `SPIRV_TABLE`, (module name, SPIR-V bytes) for every output.
fn write_table(out_dir: &Path, outputs: &[String]) {
    let mut table = String::from(
        "/// (module name, SPIR-V) of every shader build.rs compiled.\n\
         pub(crate) const SPIRV_TABLE: &[(&str, &[u8])] = &[\n",
    );
    for output in outputs {
        let name = output.strip_suffix(".spv").unwrap_or(output);
        table.push_str(&format!(
            "    ({name:?}, include_bytes!(concat!(env!(\"OUT_DIR\"), \"/{output}\"))),\n"
        ));
    }
    table.push_str("];\n");
    fs::write(out_dir.join("spirv_table.rs"), table).expect("OUT_DIR is writable");
}

fn main() {
    let manifest = PathBuf::from(
        std::env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR is set by cargo"),
    );
    let out_dir = PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR is set by cargo"));
    let dir = manifest.join("shaders");
    let common_dir = dir.join("common");
    println!("cargo:rerun-if-changed=src/raster/constants.rs");
    let compiler = Compiler::acquire().expect("glslang compiler can be acquired once per process");
    let entries = files_below(&dir);
    let mut failures = Vec::new();
    let mut modules: Vec<String> = Vec::new();
    for path in &entries {
        println!("cargo:rerun-if-changed={}", path.display());
        let Some(stage) = stage_of(path) else {
            continue;
        };
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("shader");
        let mut builds = vec![(format!("{name}.spv"), None)];
        for (file, suffix, define) in VARIANTS {
            if *file == name {
                builds.push((format!("{name}.{suffix}.spv"), Some(*define)));
            }
        }
        for (output, define) in builds {
            match compile(compiler, &common_dir, path, stage, define) {
                Ok(words) => {
                    let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
                    fs::write(out_dir.join(&output), bytes).expect("OUT_DIR is writable");
                    modules.push(output);
                }
                Err(message) => failures.push(with_file_names(&message, path)),
            }
        }
    }
    write_table(&out_dir, &modules);
    if !failures.is_empty() {
        for f in &failures {
            eprintln!("{f}");
        }
        panic!(
            "{} shader(s) failed to compile:\n{}",
            failures.len(),
            failures.join("\n")
        );
    }
}
