//! Loading a gallery scene for the gallery's image size and rendering it with the
//! linear colour and visibility kept for measuring.

use super::scenes;
use crate::backend::Backend;
use crate::error::{Error, Result};
use crate::frame::{Frame, RenderOptions};
use crate::scene::{auto_camera, parse_scene, world_bounds, Scene};
use std::path::Path;

/// The backend and the size of every render.
pub struct Studio<'a> {
    backend: &'a mut dyn Backend,
    pub width: u32,
    pub height: u32,
}

/// A rendered scene.
#[derive(Clone, Debug)]
pub struct Shot {
    pub scene: Scene,
    pub frame: Frame,
}

impl<'a> Studio<'a> {
    pub fn new(backend: &'a mut dyn Backend, (width, height): (u32, u32)) -> Self {
        Studio {
            backend,
            width,
            height,
        }
    }

    /// Name of the backend in use.
    pub fn backend_name(&self) -> &'static str {
        self.backend.name()
    }

    /// The embedded scene file `path` (`scenes/gallery/...`), parsed; an automatic camera
    /// is framed for the studio's aspect. A scene file that warns is an error: the
    /// gallery's files must say everything they mean.
    pub fn scene(&self, path: &str) -> Result<Scene> {
        let text = scenes::text(path)
            .ok_or_else(|| Error::internal(format!("{path} is not an embedded gallery scene")))?;
        let loaded = parse_scene(text, Path::new(path), Path::new("scenes/gallery"))?;
        if let Some(w) = loaded.warnings.first() {
            return Err(Error::load(path, None, format!("warning: {w}")));
        }
        let mut scene = loaded.scene;
        if loaded.camera_is_auto {
            if let Some((lo, hi)) = world_bounds(&scene.instances) {
                scene.camera = auto_camera(lo, hi, self.width as f32 / self.height as f32);
            }
        }
        Ok(scene)
    }

    /// Renders `scene` keeping the linear colour and the visibility; any message of the
    /// validation layer is an error.
    pub fn shoot(&mut self, scene: &Scene) -> Result<Shot> {
        let options = RenderOptions {
            keep_linear: true,
            keep_visibility: true,
            ..RenderOptions::new(self.width, self.height)
        };
        let (frame, _stats) = self.backend.render(scene, &options)?;
        let messages = self.backend.validation_messages();
        if !messages.is_empty() {
            return Err(Error::invalid(format!(
                "the validation layer reported {} problem(s):\n{}",
                messages.len(),
                messages.join("\n")
            )));
        }
        Ok(Shot {
            scene: scene.clone(),
            frame,
        })
    }

    /// [`scene`](Self::scene) then [`shoot`](Self::shoot), with `edit` applied between.
    pub fn shoot_file(&mut self, path: &str, edit: impl FnOnce(&mut Scene)) -> Result<Shot> {
        let mut scene = self.scene(path)?;
        edit(&mut scene);
        self.shoot(&scene)
    }

    /// Size of a render as wide as two renders side by side (for a panel of one image).
    pub fn wide_size(&self) -> (u32, u32) {
        (2 * self.width + super::sheet::GAP, self.height)
    }

    /// [`shoot_file`](Self::shoot_file) at [`wide_size`](Self::wide_size).
    pub fn shoot_file_wide(&mut self, path: &str, edit: impl FnOnce(&mut Scene)) -> Result<Shot> {
        self.shoot_file_at(path, edit, self.wide_size())
    }

    /// [`shoot_file`](Self::shoot_file) at another size.
    pub fn shoot_file_at(
        &mut self,
        path: &str,
        edit: impl FnOnce(&mut Scene),
        size: (u32, u32),
    ) -> Result<Shot> {
        let (width, height) = (self.width, self.height);
        (self.width, self.height) = size;
        let shot = self.shoot_file(path, edit);
        (self.width, self.height) = (width, height);
        shot
    }
}
