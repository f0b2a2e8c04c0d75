//! Camera transforms: world → view → clip, in Vulkan's conventions
//! (clip-space depth in [0, w], framebuffer y pointing down).

use super::types::Camera;
use glam::{Mat4, Vec3};

/// Near and far planes for geometry whose view depths (distances along the view axis)
/// lie in `[nearest, farthest]`: 5 % of margin on either side, and the near plane no
/// closer than `farthest / 10⁴` (so the f32 depth buffer keeps its precision when the eye
/// is inside or at the edge of the geometry). The one rule every automatic camera uses.
pub fn clip_planes(nearest: f32, farthest: f32) -> (f32, f32) {
    let far = farthest.max(f32::MIN_POSITIVE) * 1.05;
    let near = (nearest * 0.95).max(far * 1e-4);
    (near, far)
}

impl Camera {
    /// Unit vector from the eye towards the target, in world space.
    pub fn forward_world(&self) -> Vec3 {
        (self.target_world - self.eye_world).normalize()
    }

    /// Rotation part of the view transform: maps a camera-relative world vector
    /// (`p_world - eye_world`) to view space (camera looks down -Z, +Y up).
    pub fn world_rel_to_view(&self) -> Mat4 {
        Mat4::look_to_rh(Vec3::ZERO, self.forward_world(), self.up_world)
    }

    /// Projection from view space to Vulkan clip space for an image of `aspect = width/height`:
    /// `0 <= z <= w` inside the near/far range, and clip `y` points down the framebuffer.
    /// Orthographic (`ortho_height`): `x, y` scaled by `2/(height · aspect)`, `2/height`,
    /// `z = (d − near)/(far − near)` for view depth `d`, and `w = 1`.
    pub fn view_to_clip(&self, aspect: f32) -> Mat4 {
        let mut proj = match self.ortho_height {
            Some(h) => {
                let (half_w, half_h) = (0.5 * h * aspect, 0.5 * h);
                Mat4::orthographic_rh(-half_w, half_w, -half_h, half_h, self.near, self.far)
            }
            None => {
                Mat4::perspective_rh(self.fov_y_degrees.to_radians(), aspect, self.near, self.far)
            }
        };
        proj.y_axis.y = -proj.y_axis.y;
        proj
    }

    /// Camera-relative world space → clip space.
    pub fn world_rel_to_clip(&self, aspect: f32) -> Mat4 {
        self.view_to_clip(aspect) * self.world_rel_to_view()
    }
}
