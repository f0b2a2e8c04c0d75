//! The gallery's scene files, embedded so that `tileshade gallery` runs from any folder;
//! the same files are in `scenes/gallery/` to be opened, edited and rendered with
//! `tileshade render --scene`.

macro_rules! gallery_scenes {
    ($($name:literal),* $(,)?) => {
        /// `(path relative to the crate, text)` of every gallery scene file.
        pub static SCENES: &[(&str, &str)] = &[
            $((concat!("scenes/gallery/", $name), include_str!(concat!("../../scenes/gallery/", $name)))),*
        ];
    };
}

gallery_scenes!(
    "01-ambient.toml",
    "02-lambert.toml",
    "03-three-lights.toml",
    "04-bright-light.toml",
    "05-attenuation-none.toml",
    "05-attenuation-inverse-square.toml",
    "05-attenuation-mixed.toml",
    "06-depth-cue.toml",
    "07-specular-exponent.toml",
    "08-plastic-metal.toml",
    "09-several-lights.toml",
    "10-close-up.toml",
    "11-vertex-highlight.toml",
    "12-mach-bands.toml",
    "13-missed-highlight.toml",
    "14-silhouette-8.toml",
    "14-silhouette-24.toml",
    "14-silhouette-96.toml",
    "15-t-junction.toml",
    "16-corrugated.toml",
    "16-corrugated-crease.toml",
    "17-ellipsoid.toml",
    "18-perspective.toml",
    "18-perspective-subdivided.toml",
    "19-orientation.toml",
    "19-orientation-triangles.toml",
);

/// The text of the embedded scene `path` (`scenes/gallery/NAME.toml`).
pub fn text(path: &str) -> Option<&'static str> {
    SCENES.iter().find(|(p, _)| *p == path).map(|(_, t)| *t)
}
