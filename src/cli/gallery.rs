//! `tileshade gallery`: render the panels of `scenes/gallery/` and write them, the
//! contact sheet and the JSON of their numbers.

use super::args::{parse_size, Backend as BackendArg};
use crate::backend::{self, BackendKind};
use crate::error::{Error, Result};
use crate::gallery::{self, pending_panels, Studio};
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct GalleryArgs {
    /// Folder for NN-name.png, gallery.png and gallery.json (created when missing).
    #[arg(short, long, value_name = "DIR", default_value = "gallery")]
    pub output: PathBuf,

    /// Size of each render in a panel (a panel may put several side by side).
    #[arg(long, value_name = "WxH", value_parser = parse_size, default_value = "320x240")]
    pub size: (u32, u32),

    /// Which renderer draws the panels.
    #[arg(long, value_enum, default_value = "compute")]
    pub backend: BackendArg,

    /// Only these panels (ids such as 12-mach-bands, comma-separated).
    #[arg(long, value_name = "ID,...", value_delimiter = ',')]
    pub only: Option<Vec<String>>,

    /// Vulkan device: an index or part of a name from `tileshade devices`.
    #[arg(long, value_name = "NAME|INDEX", env = "TILESHADE_DEVICE")]
    pub device: Option<String>,

    /// Turn on the Khronos validation layer (when installed) and fail on any message.
    #[arg(long)]
    pub validation: bool,
}

/// Runs `tileshade gallery`.
pub fn run(args: &GalleryArgs) -> Result<()> {
    if let Some(only) = &args.only {
        if let Some(bad) = only
            .iter()
            .find(|id| !gallery::PANELS.iter().any(|p| p.id == id.as_str()))
        {
            let ids: Vec<&str> = gallery::PANELS.iter().map(|p| p.id).collect();
            return Err(Error::invalid(format!(
                "--only {bad}: no such panel (panels: {})",
                ids.join(", ")
            )));
        }
    }
    let (w, h) = args.size;
    let (min_w, min_h) = gallery::MIN_SIZE;
    if w < min_w || h < min_h {
        return Err(Error::invalid(format!(
            "--size {w}x{h}: the gallery's renders need at least {min_w}x{min_h}"
        )));
    }
    let kind = match args.backend {
        BackendArg::Compute => BackendKind::Compute,
        BackendArg::VkGraphics => BackendKind::VkGraphics,
        BackendArg::Reference => BackendKind::Reference,
    };
    let config = super::backend_config(args.device.as_deref(), args.validation);
    let mut renderer = backend::open(kind, &config)?;
    let backend_name = renderer.name();
    let mut studio = Studio::new(renderer.as_mut(), args.size);
    let panels = gallery::render_panels(&mut studio, args.only.as_deref())?;
    for p in &panels {
        println!("{}  {}", p.id, p.title);
        for n in &p.numbers {
            println!("    {}", n.caption());
        }
    }
    let pending = pending_panels();
    for p in &pending {
        println!("{}  {} — pending: needs {}", p.id, p.title, p.waits_for);
    }
    let written = gallery::write_gallery(&args.output, &panels, &pending, backend_name, args.size)?;
    eprintln!("wrote {} files to {}", written.len(), args.output.display());
    Ok(())
}
