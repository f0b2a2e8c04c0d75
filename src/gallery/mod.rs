//! `tileshade gallery`: the lecture's figures, each rendered from a scene file of
//! `scenes/gallery/` (embedded in the binary, so it runs from any folder) and measured.
//!
//! Every panel is one image (a composite of one or more renders side by side) and at
//! least one number measured on the rendered frames (their linear colour and visibility,
//! [`Frame`](crate::Frame)), with the closed form it should equal where there is one
//! ([`closed_form`]); `tests/gallery.rs` asserts each number against that closed form and
//! against the same panel rendered by the f64 reference renderer.
//!
//! - [`scenes`]: the embedded scene files;
//! - [`studio`]: loading a scene for the gallery's image size and rendering it;
//! - [`measure`]: pixel statistics, projections and pixel rays;
//! - [`closed_form`]: the illumination model at an exactly known point, in f64;
//! - [`panels`]: the panels, each a function from the studio to an image and numbers;
//! - [`sheet`]: labelled composites, the zoomed crop, the profile plot, the contact sheet;
//! - [`output`]: `NN-name.png`, `gallery.png` and `gallery.json`.

pub mod closed_form;
pub mod measure;
pub mod output;
pub mod panels;
pub mod scenes;
pub mod sheet;
pub mod studio;

pub use output::write_gallery;
pub use panels::{pending_panels, render_panels, PANELS};
pub use studio::Studio;

use image::RgbaImage;

/// Size of each render in a panel when the command gives none.
pub const DEFAULT_SIZE: (u32, u32) = (320, 240);

/// The smallest render size the panels' measurements are made for.
pub const MIN_SIZE: (u32, u32) = (240, 180);

/// One measured number of a panel.
#[derive(Clone, Debug, PartialEq)]
pub struct Number {
    /// What was measured, e.g. `peak, Gouraud`.
    pub name: String,
    pub measured: f64,
    /// The closed form it should equal, where the panel has one.
    pub expected: Option<f64>,
    /// Largest accepted `|measured − expected|`, and `|measured − measured by the f64
    /// reference|`.
    pub tolerance: f64,
    /// Where `expected` comes from, in words.
    pub oracle: String,
}

impl Number {
    /// A number with a closed form.
    pub fn closed(
        name: impl Into<String>,
        measured: f64,
        expected: f64,
        tolerance: f64,
        oracle: impl Into<String>,
    ) -> Self {
        Number {
            name: name.into(),
            measured,
            expected: Some(expected),
            tolerance,
            oracle: oracle.into(),
        }
    }

    /// A number checked only against the f64 reference renderer.
    pub fn versus_reference(name: impl Into<String>, measured: f64, tolerance: f64) -> Self {
        Number {
            name: name.into(),
            measured,
            expected: None,
            tolerance,
            oracle: "the f64 reference renderer".to_string(),
        }
    }

    /// `measured` (and `= expected` when there is one), for captions.
    pub fn caption(&self) -> String {
        match self.expected {
            Some(e) => format!(
                "{}: {} (closed form {})",
                self.name,
                short(self.measured),
                short(e)
            ),
            None => format!(
                "{}: {} (vs the f64 reference)",
                self.name,
                short(self.measured)
            ),
        }
    }
}

/// A number with three significant decimals, integers without a fraction.
pub fn short(v: f64) -> String {
    if v == v.round() && v.abs() < 1e6 {
        format!("{v:.0}")
    } else {
        format!("{v:.3}")
    }
}

/// What a panel produced.
#[derive(Clone, Debug)]
pub struct Panel {
    /// `NN-name`, the file stem of its image.
    pub id: String,
    /// Short title, e.g. `Mach bands`.
    pub title: String,
    /// What it shows, one sentence.
    pub shows: String,
    /// The scene files it renders (relative to the crate) and how.
    pub scenes: Vec<String>,
    pub numbers: Vec<Number>,
    pub image: RgbaImage,
}

/// A panel that cannot be drawn yet, and what it waits for.
#[derive(Clone, Debug, PartialEq)]
pub struct PendingPanel {
    pub id: String,
    pub title: String,
    pub waits_for: String,
    pub scenes: Vec<String>,
}
