//! An orbit camera: yaw/pitch/distance around a target point, z up.

use rapier3d::math::glamx::{Mat4, Vec3, Vec4};

/// Orbit/pan/zoom camera state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Point orbited around (m, world).
    pub target: Vec3,
    /// Angle about world z (rad); 0 looks from +x.
    pub yaw: f32,
    /// Elevation above the xy plane (rad), within ±[`Camera::MAX_PITCH`].
    pub pitch: f32,
    /// Distance from the target (m).
    pub distance: f32,
    /// Vertical field of view (rad).
    pub fov_y: f32,
}

impl Default for Camera {
    /// Looks at the hand's fingers, thumb and the object from the thumb's side.
    fn default() -> Self {
        Self {
            target: Vec3::new(0.05, 0.007, 0.12),
            yaw: 110f32.to_radians(),
            pitch: 20f32.to_radians(),
            distance: 0.45,
            fov_y: 40f32.to_radians(),
        }
    }
}

impl Camera {
    /// Largest |pitch| (just short of straight up/down, where `look_at` degenerates).
    pub const MAX_PITCH: f32 = 1.55;
    /// Closest and farthest zoom (m).
    pub const DISTANCE_RANGE: (f32, f32) = (0.03, 10.0);

    /// The eye position.
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(cp * cy, cp * sy, sp)
    }

    /// World → clip transform for a viewport of `aspect` = width / height (wgpu depth 0..1).
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let near = (self.distance * 0.01).max(1e-4);
        let far = self.distance * 20.0 + 1.0;
        perspective(self.fov_y, aspect, near, far) * look_at(self.eye(), self.target, Vec3::Z)
    }

    /// This camera's direction, moved and zoomed so a sphere around `lo`..`hi` fills the view.
    pub fn framing(&self, lo: Vec3, hi: Vec3) -> Self {
        if !(lo.is_finite() && hi.is_finite()) || hi.cmplt(lo).any() {
            return *self;
        }
        let radius = ((hi - lo).length() * 0.5).max(0.01);
        let (dmin, dmax) = Self::DISTANCE_RANGE;
        Self {
            target: (lo + hi) * 0.5,
            distance: (radius / (self.fov_y * 0.5).tan() * 1.05).clamp(dmin, dmax),
            ..*self
        }
    }

    /// Orbits by a mouse drag of `(dx, dy)` pixels.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        if dx.is_finite() && dy.is_finite() {
            self.yaw -= dx * 0.008;
            self.pitch = (self.pitch + dy * 0.008).clamp(-Self::MAX_PITCH, Self::MAX_PITCH);
        }
    }

    /// Pans so the scene follows a drag of `(dx, dy)` pixels in a viewport `height` pixels tall.
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32) {
        if !(dx.is_finite() && dy.is_finite() && height > 0.0) {
            return;
        }
        let forward = (self.target - self.eye()).normalize_or_zero();
        let right = forward.cross(Vec3::Z).normalize_or_zero();
        let up = right.cross(forward);
        let metres_per_px = 2.0 * self.distance * (self.fov_y / 2.0).tan() / height;
        self.target += (-dx * right + dy * up) * metres_per_px;
    }

    /// Zooms by `factor` (< 1 moves closer).
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            let (lo, hi) = Self::DISTANCE_RANGE;
            self.distance = (self.distance * factor).clamp(lo, hi);
        }
    }
}

/// Right-handed perspective projection onto wgpu's clip space (depth 0 at `near`, 1 at `far`).
fn perspective(fov_y: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
    let f = 1.0 / (fov_y * 0.5).tan();
    let r = far / (near - far);
    Mat4::from_cols(
        Vec4::new(f / aspect, 0.0, 0.0, 0.0),
        Vec4::new(0.0, f, 0.0, 0.0),
        Vec4::new(0.0, 0.0, r, -1.0),
        Vec4::new(0.0, 0.0, r * near, 0.0),
    )
}

/// Right-handed view matrix looking from `eye` at `target` with `up` up.
fn look_at(eye: Vec3, target: Vec3, up: Vec3) -> Mat4 {
    let f = (target - eye).normalize_or_zero();
    let s = f.cross(up).normalize_or_zero();
    let u = s.cross(f);
    Mat4::from_cols(
        Vec4::new(s.x, u.x, -f.x, 0.0),
        Vec4::new(s.y, u.y, -f.y, 0.0),
        Vec4::new(s.z, u.z, -f.z, 0.0),
        Vec4::new(-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_projects_to_the_centre() {
        let c = Camera::default();
        let p = c.view_proj(16.0 / 9.0).project_point3(c.target);
        assert!(p.x.abs() < 1e-5 && p.y.abs() < 1e-5 && (0.0..1.0).contains(&p.z));
    }

    #[test]
    fn orbit_pan_zoom_stay_in_range() {
        let mut c = Camera::default();
        c.orbit(0.0, 1e6);
        assert!(c.pitch <= Camera::MAX_PITCH);
        c.zoom(1e-9);
        assert_eq!(c.distance, Camera::DISTANCE_RANGE.0);
        c.zoom(f32::NAN);
        assert_eq!(c.distance, Camera::DISTANCE_RANGE.0);
        let before = c.target;
        c.pan(10.0, 0.0, 100.0);
        assert!((c.target - before).length() > 0.0);
        c.pan(f32::NAN, 0.0, 100.0);
        assert!(c.target.is_finite());
    }
}
