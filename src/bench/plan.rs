//! What a benchmark run measures: the sweep axes, the presets and the list of cases.
//!
//! A [`Sweep`] names the values of each axis (scenes, shading models, image sizes, light
//! counts, model terms) and a base value of each. [`Sweep::cases`] turns it into cases:
//!
//! - [`Design::OneAtATime`] (the default): every scene × every shading model at the base
//!   size, light count and terms; then every size × every shading model, every light
//!   count and every terms combination, each around the base scene (base shading for
//!   lights and terms). Duplicates are dropped; the order is the order above.
//! - [`Design::Grid`]: the full cartesian product of all axes.
//!
//! Nothing here touches the file system or the GPU.

use crate::scene::ShadingModel;
use serde::Serialize;
use std::fmt;

/// A closed-form surface that is tessellated to a chosen triangle count.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Shape {
    Sphere,
    Torus,
}

impl Shape {
    pub fn name(self) -> &'static str {
        match self {
            Shape::Sphere => "sphere",
            Shape::Torus => "torus",
        }
    }
}

/// Which geometry a case renders.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum SceneSpec {
    /// `NAME.obj` from the meshes folder.
    Mesh { name: String },
    /// An analytic surface tessellated to about `triangles` triangles.
    Analytic { shape: Shape, triangles: u64 },
    /// A scene file rendered exactly as it says (camera, lights, materials, size).
    File { path: std::path::PathBuf },
}

impl SceneSpec {
    pub fn is_analytic(&self) -> bool {
        matches!(self, SceneSpec::Analytic { .. })
    }
}

/// `1234` → "1234", `25000` → "25k", `2000000` → "2M" (exact multiples only).
pub fn short_count(n: u64) -> String {
    if n >= 1_000_000 && n.is_multiple_of(1_000_000) {
        format!("{}M", n / 1_000_000)
    } else if n >= 1_000 && n.is_multiple_of(1_000) {
        format!("{}k", n / 1_000)
    } else {
        n.to_string()
    }
}

impl fmt::Display for SceneSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SceneSpec::Mesh { name } => write!(f, "{name}"),
            SceneSpec::File { path } => write!(
                f,
                "{}",
                path.file_stem().unwrap_or_default().to_string_lossy()
            ),
            SceneSpec::Analytic { shape, triangles } => {
                write!(f, "{}-{}", shape.name(), short_count(*triangles))
            }
        }
    }
}

/// Which optional terms of the illumination model are on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct Terms {
    pub specular: bool,
    pub attenuation: bool,
    pub depth_cue: bool,
}

impl Terms {
    pub const ALL: Terms = Terms {
        specular: true,
        attenuation: true,
        depth_cue: true,
    };
    pub const NONE: Terms = Terms {
        specular: false,
        attenuation: false,
        depth_cue: false,
    };

    /// Parses `all`, `none`, `no-specular` / `no-attenuation` / `no-depth-cue` (all but
    /// one), or terms joined by `+` (`specular+depth-cue`: those on, the rest off).
    pub fn parse(text: &str) -> Result<Terms, String> {
        let t = text.trim().to_ascii_lowercase();
        match t.as_str() {
            "all" => return Ok(Terms::ALL),
            "none" => return Ok(Terms::NONE),
            _ => {}
        }
        if let Some(rest) = t.strip_prefix("no-") {
            let mut terms = Terms::ALL;
            *terms.field(rest).ok_or_else(|| Self::unknown(rest))? = false;
            return Ok(terms);
        }
        let mut terms = Terms::NONE;
        for part in t.split('+') {
            *terms
                .field(part.trim())
                .ok_or_else(|| Self::unknown(part))? = true;
        }
        Ok(terms)
    }

    fn unknown(part: &str) -> String {
        format!(
            "unknown model term '{part}': use all, none, no-TERM or TERM+TERM with TERM one of \
             specular, attenuation, depth-cue"
        )
    }

    fn field(&mut self, name: &str) -> Option<&mut bool> {
        match name {
            "specular" | "spec" => Some(&mut self.specular),
            "attenuation" | "att" => Some(&mut self.attenuation),
            "depth-cue" | "depthcue" | "cue" => Some(&mut self.depth_cue),
            _ => None,
        }
    }

    /// Short label: `S`, `A`, `D` for each term on (`SAD` = all), `-` for none.
    pub fn label(self) -> String {
        let mut s = String::new();
        if self.specular {
            s.push('S');
        }
        if self.attenuation {
            s.push('A');
        }
        if self.depth_cue {
            s.push('D');
        }
        if s.is_empty() {
            s.push('-');
        }
        s
    }
}

/// The name of a shading model as the flags spell it.
pub fn shading_name(s: ShadingModel) -> &'static str {
    match s {
        ShadingModel::Flat => "flat",
        ShadingModel::Gouraud => "gouraud",
        ShadingModel::Phong => "phong",
    }
}

/// One thing to measure.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct Case {
    pub scene: SceneSpec,
    pub shading: ShadingModel,
    pub width: u32,
    pub height: u32,
    pub lights: u32,
    pub terms: Terms,
}

impl Case {
    /// `scene/shading/WxH/Ln/terms`, e.g. `sphere-5k/phong/256x256/L2/SAD`.
    pub fn id(&self) -> String {
        format!(
            "{}/{}/{}x{}/L{}/{}",
            self.scene,
            shading_name(self.shading),
            self.width,
            self.height,
            self.lights,
            self.terms.label()
        )
    }

    pub fn pixels(&self) -> u64 {
        u64::from(self.width) * u64::from(self.height)
    }
}

/// How the axes combine into cases.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Design {
    /// Vary one axis at a time around the base case (scenes × shading models together).
    OneAtATime,
    /// Every combination of every axis.
    Grid,
}

/// The named starting points.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// About a minute on a 2-core lavapipe machine (release build): a smoke test.
    Quick,
    /// Every mesh, spheres and tori up to 2M triangles, sizes up to 3840×2160.
    Full,
}

/// The meshes of the shared meshes folder, in the order the full preset uses them.
pub const ALL_MESHES: [&str; 8] = [
    "teapot",
    "bunny-lowres",
    "bunny",
    "dragon-200k",
    "spider",
    "ship",
    "teapots",
    "sponza",
];

/// The axes of a run and their base values.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Sweep {
    pub preset: Preset,
    pub design: Design,
    /// Mesh names (files `NAME.obj` in the meshes folder).
    pub meshes: Vec<String>,
    /// Analytic shapes, each at every count of `triangle_counts`.
    pub shapes: Vec<Shape>,
    pub triangle_counts: Vec<u64>,
    /// Analytic scenes at explicit counts (`--scenes sphere:20000`), after the others.
    pub extra_scenes: Vec<SceneSpec>,
    pub shadings: Vec<ShadingModel>,
    pub sizes: Vec<(u32, u32)>,
    pub lights: Vec<u32>,
    pub terms: Vec<Terms>,
    /// Wanted base values; when absent from their axis the axis' first value is used.
    pub base_scene: SceneSpec,
    pub base_shading: ShadingModel,
    pub base_size: (u32, u32),
    pub base_lights: u32,
    pub base_terms: Terms,
    /// Timed frames per case and backend, after one warm-up frame.
    pub frames: u32,
    /// The f64 reference is rendered only for cases with at most this many triangles...
    pub reference_max_triangles: u64,
    /// ...and at most this many pixels.
    pub reference_max_pixels: u64,
    /// Scene files (`--scene`): when given, the sweep is exactly one case per file.
    pub scene_file_cases: Vec<Case>,
    /// Scene-file cases run after the sweep's own (`--peers` without `--scene`: the peers'
    /// scene files in `bench/peers/scenes/`).
    pub appended_cases: Vec<Case>,
}

const ALL_SHADINGS: [ShadingModel; 3] = [
    ShadingModel::Flat,
    ShadingModel::Gouraud,
    ShadingModel::Phong,
];

impl Sweep {
    pub fn preset(preset: Preset) -> Sweep {
        match preset {
            Preset::Quick => Sweep {
                preset,
                design: Design::OneAtATime,
                meshes: vec!["teapot".into()],
                shapes: vec![Shape::Sphere, Shape::Torus],
                triangle_counts: vec![200, 5_000, 50_000],
                extra_scenes: Vec::new(),
                shadings: ALL_SHADINGS.to_vec(),
                sizes: vec![(256, 256), (512, 512)],
                lights: vec![2, 4],
                terms: vec![Terms::ALL, Terms::NONE],
                base_scene: SceneSpec::Analytic {
                    shape: Shape::Sphere,
                    triangles: 5_000,
                },
                base_shading: ShadingModel::Phong,
                base_size: (256, 256),
                base_lights: 2,
                base_terms: Terms::ALL,
                frames: 5,
                reference_max_triangles: 1_000_000,
                reference_max_pixels: 1920 * 1080,
                scene_file_cases: Vec::new(),
                appended_cases: Vec::new(),
            },
            Preset::Full => Sweep {
                preset,
                design: Design::OneAtATime,
                meshes: ALL_MESHES.iter().map(|s| s.to_string()).collect(),
                shapes: vec![Shape::Sphere, Shape::Torus],
                // 2M triangles exceed lavapipe's 128 MiB maxStorageBufferRange: the
                // compute path renders them in chunks.
                triangle_counts: vec![100, 2_000, 20_000, 200_000, 1_000_000, 2_000_000],
                extra_scenes: Vec::new(),
                shadings: ALL_SHADINGS.to_vec(),
                sizes: vec![
                    (256, 256),
                    (640, 480),
                    (1280, 720),
                    (1920, 1080),
                    (3840, 2160),
                ],
                lights: vec![1, 2, 4, 8],
                terms: vec![
                    Terms::ALL,
                    Terms::NONE,
                    Terms::parse("no-specular").unwrap_or(Terms::ALL),
                    Terms::parse("no-attenuation").unwrap_or(Terms::ALL),
                    Terms::parse("no-depth-cue").unwrap_or(Terms::ALL),
                ],
                base_scene: SceneSpec::Mesh {
                    name: "bunny".into(),
                },
                base_shading: ShadingModel::Phong,
                base_size: (1280, 720),
                base_lights: 2,
                base_terms: Terms::ALL,
                frames: 5,
                reference_max_triangles: 500_000,
                reference_max_pixels: 1920 * 1080,
                scene_file_cases: Vec::new(),
                appended_cases: Vec::new(),
            },
        }
    }

    /// Every scene of the sweep: meshes, then each shape at each count, then the extras.
    pub fn scenes(&self) -> Vec<SceneSpec> {
        let mut out: Vec<SceneSpec> = self
            .meshes
            .iter()
            .map(|name| SceneSpec::Mesh { name: name.clone() })
            .collect();
        for &shape in &self.shapes {
            for &triangles in &self.triangle_counts {
                out.push(SceneSpec::Analytic { shape, triangles });
            }
        }
        out.extend(self.extra_scenes.iter().cloned());
        dedup(out)
    }

    fn base_of<T: Clone + PartialEq>(axis: &[T], wanted: &T) -> Option<T> {
        if axis.contains(wanted) {
            Some(wanted.clone())
        } else {
            axis.first().cloned()
        }
    }

    /// The base case: each axis' base value (or its first value when the base is not on
    /// the axis). `None` when an axis is empty.
    pub fn base_case(&self) -> Option<Case> {
        let (width, height) = Self::base_of(&self.sizes, &self.base_size)?;
        Some(Case {
            scene: Self::base_of(&self.scenes(), &self.base_scene)?,
            shading: Self::base_of(&self.shadings, &self.base_shading)?,
            width,
            height,
            lights: Self::base_of(&self.lights, &self.base_lights)?,
            terms: Self::base_of(&self.terms, &self.base_terms)?,
        })
    }

    /// The cases to run, in order, without duplicates (empty when an axis is empty).
    pub fn cases(&self) -> Vec<Case> {
        if !self.scene_file_cases.is_empty() {
            return self.scene_file_cases.clone();
        }
        let Some(base) = self.base_case() else {
            return Vec::new();
        };
        let scenes = self.scenes();
        let mut out = Vec::new();
        match self.design {
            Design::Grid => {
                for scene in &scenes {
                    for &shading in &self.shadings {
                        for &(width, height) in &self.sizes {
                            for &lights in &self.lights {
                                for &terms in &self.terms {
                                    out.push(Case {
                                        scene: scene.clone(),
                                        shading,
                                        width,
                                        height,
                                        lights,
                                        terms,
                                    });
                                }
                            }
                        }
                    }
                }
            }
            Design::OneAtATime => {
                for scene in &scenes {
                    for &shading in &self.shadings {
                        out.push(Case {
                            scene: scene.clone(),
                            shading,
                            ..base.clone()
                        });
                    }
                }
                for &(width, height) in &self.sizes {
                    for &shading in &self.shadings {
                        out.push(Case {
                            shading,
                            width,
                            height,
                            ..base.clone()
                        });
                    }
                }
                for &lights in &self.lights {
                    out.push(Case {
                        lights,
                        ..base.clone()
                    });
                }
                for &terms in &self.terms {
                    out.push(Case {
                        terms,
                        ..base.clone()
                    });
                }
            }
        }
        out.extend(self.appended_cases.iter().cloned());
        dedup(out)
    }

    /// Whether the f64 reference is rendered for `case`.
    pub fn reference_wanted(&self, case: &Case, triangles: u64) -> bool {
        triangles <= self.reference_max_triangles && case.pixels() <= self.reference_max_pixels
    }
}

fn dedup<T: Clone + Eq + std::hash::Hash>(items: Vec<T>) -> Vec<T> {
    let mut seen = std::collections::HashSet::new();
    items
        .into_iter()
        .filter(|c| seen.insert(c.clone()))
        .collect()
}

/// Parses a triangle count: `5000`, `20k`, `2M` (at least 1).
pub fn parse_count(text: &str) -> Result<u64, String> {
    let t = text.trim();
    let (digits, scale) = match t.chars().last() {
        Some('k' | 'K') => (&t[..t.len() - 1], 1_000),
        Some('m' | 'M') => (&t[..t.len() - 1], 1_000_000),
        _ => (t, 1),
    };
    let value: f64 = digits
        .parse()
        .map_err(|_| format!("'{text}' is not a count such as 5000, 20k or 2M"))?;
    let n = (value * scale as f64).round();
    if !(1.0..=1e10).contains(&n) {
        return Err(format!("'{text}': the count must be between 1 and 10^10"));
    }
    Ok(n as u64)
}

/// One item of `--scenes`: `sphere` / `torus` (at every `--triangles` count),
/// `sphere:20k` (one count), or a mesh name (`bunny`, or `bunny.obj`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SceneArg {
    Shape(Shape),
    ShapeAt(Shape, u64),
    Mesh(String),
}

pub fn parse_scene_arg(text: &str) -> Result<SceneArg, String> {
    let t = text.trim();
    let shape = |s: &str| match s.to_ascii_lowercase().as_str() {
        "sphere" => Some(Shape::Sphere),
        "torus" => Some(Shape::Torus),
        _ => None,
    };
    if let Some((name, count)) = t.split_once(':') {
        let s = shape(name).ok_or_else(|| {
            format!("'{t}': only sphere and torus take a triangle count (sphere:20k)")
        })?;
        return Ok(SceneArg::ShapeAt(s, parse_count(count)?));
    }
    if let Some(s) = shape(t) {
        return Ok(SceneArg::Shape(s));
    }
    let name = t.strip_suffix(".obj").unwrap_or(t);
    if name.is_empty() || name.contains(['/', '\\']) {
        return Err(format!(
            "'{t}': a mesh is named without its folder (see --meshes), e.g. bunny"
        ));
    }
    Ok(SceneArg::Mesh(name.to_string()))
}

impl Sweep {
    /// Replaces the scene axis by `--scenes` items.
    pub fn set_scenes(&mut self, items: &[SceneArg]) {
        self.meshes.clear();
        self.shapes.clear();
        self.extra_scenes.clear();
        for item in items {
            match item {
                SceneArg::Mesh(name) => {
                    if !self.meshes.contains(name) {
                        self.meshes.push(name.clone())
                    }
                }
                SceneArg::Shape(s) => {
                    if !self.shapes.contains(s) {
                        self.shapes.push(*s)
                    }
                }
                SceneArg::ShapeAt(shape, triangles) => {
                    self.extra_scenes.push(SceneSpec::Analytic {
                        shape: *shape,
                        triangles: *triangles,
                    })
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quick_preset_cases() {
        let sweep = Sweep::preset(Preset::Quick);
        let cases = sweep.cases();
        // 7 scenes × 3 shadings; 512² × 3 shadings; 4 lights; terms none.
        assert_eq!(sweep.scenes().len(), 7);
        assert_eq!(cases.len(), 21 + 3 + 1 + 1);
        let base = sweep.base_case().expect("axes are not empty");
        assert_eq!(base.id(), "sphere-5k/phong/256x256/L2/SAD");
        assert!(cases.contains(&base));
        assert_eq!(
            cases.iter().filter(|c| c.scene.is_analytic()).count(),
            18 + 5
        );
        assert!(cases.iter().any(|c| c.id() == "teapot/flat/256x256/L2/SAD"));
        assert!(cases
            .iter()
            .any(|c| c.id() == "sphere-5k/gouraud/512x512/L2/SAD"));
        assert!(cases
            .iter()
            .any(|c| c.id() == "sphere-5k/phong/256x256/L4/SAD"));
        assert!(cases
            .iter()
            .any(|c| c.id() == "sphere-5k/phong/256x256/L2/-"));
        let ids: std::collections::HashSet<String> = cases.iter().map(Case::id).collect();
        assert_eq!(ids.len(), cases.len(), "no duplicates");
    }

    #[test]
    fn full_preset_cases() {
        let sweep = Sweep::preset(Preset::Full);
        assert_eq!(sweep.scenes().len(), 8 + 2 * 6);
        let cases = sweep.cases();
        // 20 × 3 + 4 more sizes × 3 + 3 more light counts + 4 more term sets.
        assert_eq!(cases.len(), 60 + 12 + 3 + 4);
        assert!(cases
            .iter()
            .any(|c| c.id() == "sphere-2M/phong/1280x720/L2/SAD"));
        assert!(cases
            .iter()
            .any(|c| c.id() == "bunny/flat/3840x2160/L2/SAD"));
        assert!(cases
            .iter()
            .any(|c| c.id() == "bunny/phong/1280x720/L8/SAD"));
        assert!(cases.iter().any(|c| c.id() == "bunny/phong/1280x720/L2/AD"));
        let biggest = cases.iter().map(Case::pixels).max();
        assert_eq!(biggest, Some(3840 * 2160));
    }

    #[test]
    fn flag_filters_shape_the_plan() {
        let mut sweep = Sweep::preset(Preset::Quick);
        sweep.set_scenes(&[
            parse_scene_arg("torus:20k").expect("valid"),
            parse_scene_arg("bunny.obj").expect("valid"),
        ]);
        sweep.shadings = vec![ShadingModel::Gouraud];
        sweep.sizes = vec![(64, 48)];
        sweep.lights = vec![1];
        sweep.terms = vec![Terms::NONE];
        let cases = sweep.cases();
        let ids: Vec<String> = cases.iter().map(Case::id).collect();
        // Base scene sphere-5k is not on the axis: the first scene (bunny) is the base.
        assert_eq!(
            ids,
            ["bunny/gouraud/64x48/L1/-", "torus-20k/gouraud/64x48/L1/-"]
        );

        sweep.design = Design::Grid;
        sweep.sizes = vec![(64, 48), (32, 32)];
        sweep.lights = vec![1, 2, 3];
        assert_eq!(sweep.cases().len(), 2 * 2 * 3);

        sweep.shadings.clear();
        assert!(sweep.cases().is_empty());
    }

    #[test]
    fn shapes_expand_over_counts() {
        let mut sweep = Sweep::preset(Preset::Quick);
        sweep.set_scenes(&[parse_scene_arg("sphere").expect("valid")]);
        sweep.triangle_counts = vec![100, 2_000_000];
        let scenes: Vec<String> = sweep.scenes().iter().map(|s| s.to_string()).collect();
        assert_eq!(scenes, ["sphere-100", "sphere-2M"]);
    }

    #[test]
    fn parsers() {
        assert_eq!(parse_count("20k"), Ok(20_000));
        assert_eq!(parse_count("2M"), Ok(2_000_000));
        assert_eq!(parse_count("1.5k"), Ok(1_500));
        assert!(parse_count("0").is_err());
        assert!(parse_count("lots").is_err());
        assert_eq!(Terms::parse("all"), Ok(Terms::ALL));
        assert_eq!(Terms::parse("none").map(Terms::label), Ok("-".to_string()));
        assert_eq!(
            Terms::parse("no-specular").map(Terms::label),
            Ok("AD".into())
        );
        assert_eq!(
            Terms::parse("specular+depth-cue").map(Terms::label),
            Ok("SD".into())
        );
        assert!(Terms::parse("shadows").is_err());
        assert!(parse_scene_arg("cube:10").is_err());
        assert!(parse_scene_arg("a/b.obj").is_err());
        assert_eq!(
            parse_scene_arg("sphere:2M"),
            Ok(SceneArg::ShapeAt(Shape::Sphere, 2_000_000))
        );
    }

    #[test]
    fn reference_threshold() {
        let sweep = Sweep::preset(Preset::Full);
        let case = sweep.base_case().expect("axes are not empty");
        assert!(sweep.reference_wanted(&case, 70_000));
        assert!(!sweep.reference_wanted(&case, 1_000_000));
        let big = Case {
            width: 3840,
            height: 2160,
            ..case
        };
        assert!(!sweep.reference_wanted(&big, 1_000));
    }
}
