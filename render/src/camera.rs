//! The orbit camera: it looks at a target from a distance, at a yaw about Z (Z is up) and a
//! pitch above the floor; orbit, pan and zoom; the standard views (iso, front, side, top); fit to
//! the scene; and the ray through a pixel, for picking.

use glam::{Mat4, Vec3};

/// One of the standard views.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// From the front-left, above: the default.
    Iso,
    /// From the front (+X toward −X).
    Front,
    /// From the side (−Y toward +Y).
    Side,
    /// From above.
    Top,
}

impl View {
    /// Parses `iso`, `front`, `side` or `top`.
    #[must_use]
    pub fn parse(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "iso" => Some(Self::Iso),
            "front" => Some(Self::Front),
            "side" => Some(Self::Side),
            "top" => Some(Self::Top),
            _ => None,
        }
    }

    /// (yaw, pitch) in radians.
    #[must_use]
    pub fn angles(self) -> (f32, f32) {
        let d = f32::to_radians;
        match self {
            Self::Iso => (d(-40.0), d(28.0)),
            Self::Front => (0.0, d(8.0)),
            Self::Side => (d(-90.0), d(8.0)),
            Self::Top => (d(-90.0), d(89.5)),
        }
    }
}

/// An orbit camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// What it looks at, metres.
    pub target: Vec3,
    /// Angle about Z of the eye around the target, radians (0: the eye on +X).
    pub yaw: f32,
    /// Angle of the eye above the target's horizontal plane, radians.
    pub pitch: f32,
    /// Distance from the target, metres.
    pub distance: f32,
    /// Vertical field of view, radians.
    pub fov_y: f32,
}

impl Default for Camera {
    fn default() -> Self {
        let (yaw, pitch) = View::Iso.angles();
        Self {
            target: Vec3::new(0.6, 0.0, 0.9),
            yaw,
            pitch,
            distance: 4.8,
            fov_y: 40f32.to_radians(),
        }
    }
}

/// Pitch is kept within ±this, radians, so that the up vector stays defined.
const MAX_PITCH: f32 = 1.562_069_7;

impl Camera {
    /// The eye's position.
    #[must_use]
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + Vec3::new(cp * cy, cp * sy, sp) * self.distance
    }

    /// World to view.
    #[must_use]
    pub fn view(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye(), self.target, Vec3::Z)
    }

    /// View to clip space (depth 0…1), for an aspect ratio width / height.
    #[must_use]
    pub fn projection(&self, aspect: f32) -> Mat4 {
        let near = (self.distance * 0.01).max(0.01);
        let far = self.distance * 20.0 + 10.0;
        glam::camera::rh::proj::directx::perspective(self.fov_y, aspect.max(1e-3), near, far)
    }

    /// World to clip space.
    #[must_use]
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }

    /// Turns to a standard view, keeping the target and distance.
    pub fn set_view(&mut self, view: View) {
        (self.yaw, self.pitch) = view.angles();
    }

    /// Orbits by these angles (radians).
    pub fn orbit(&mut self, d_yaw: f32, d_pitch: f32) {
        self.yaw += d_yaw;
        self.pitch = (self.pitch + d_pitch).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Moves the target across the view by fractions of the view's height.
    pub fn pan(&mut self, right: f32, up: f32) {
        let view = self.view();
        let right_dir = Vec3::new(view.x_axis.x, view.y_axis.x, view.z_axis.x);
        let up_dir = Vec3::new(view.x_axis.y, view.y_axis.y, view.z_axis.y);
        let height = 2.0 * self.distance * (self.fov_y / 2.0).tan();
        self.target += (right_dir * right + up_dir * up) * height;
    }

    /// Moves the eye toward the target (factor < 1) or away from it.
    pub fn zoom(&mut self, factor: f32) {
        self.distance = (self.distance * factor).clamp(0.05, 500.0);
    }

    /// Frames a box, seen at this aspect ratio, keeping the view's direction.
    pub fn fit(&mut self, (lo, hi): (Vec3, Vec3), aspect: f32) {
        self.target = lo.midpoint(hi);
        let radius = ((hi - lo).length() / 2.0).max(0.05);
        let vertical = self.fov_y / 2.0;
        let horizontal = (vertical.tan() * aspect.max(1e-3)).atan();
        self.distance = radius / vertical.min(horizontal).sin() * 1.05;
    }

    /// The ray through pixel (`x`, `y`) of a `width` × `height` image: origin and unit direction.
    #[must_use]
    pub fn ray(&self, x: f32, y: f32, width: u32, height: u32) -> (Vec3, Vec3) {
        let (w, h) = (width.max(1) as f32, height.max(1) as f32);
        let ndc_x = 2.0 * (x + 0.5) / w - 1.0;
        let ndc_y = 1.0 - 2.0 * (y + 0.5) / h;
        let inverse = self.view_projection(w / h).inverse();
        let near = inverse.project_point3(Vec3::new(ndc_x, ndc_y, 0.0));
        let far = inverse.project_point3(Vec3::new(ndc_x, ndc_y, 1.0));
        (near, (far - near).normalize())
    }

    /// The pixel where a world point is drawn, if it is in front of the camera.
    #[must_use]
    pub fn project(&self, p: Vec3, width: u32, height: u32) -> Option<(f32, f32)> {
        self.projector(width, height).project(p)
    }

    /// Projects many points into one `width` × `height` image: the matrices worked out once.
    #[must_use]
    pub fn projector(&self, width: u32, height: u32) -> Projector {
        let (w, h) = (width.max(1) as f32, height.max(1) as f32);
        Projector { view_projection: self.view_projection(w / h), w, h }
    }
}

/// World points to pixels for one camera and image size (see [`Camera::projector`]).
#[derive(Debug, Clone, Copy)]
pub struct Projector {
    view_projection: Mat4,
    w: f32,
    h: f32,
}

impl Projector {
    /// The pixel where a world point is drawn, if it is in front of the camera.
    #[must_use]
    pub fn project(&self, p: Vec3) -> Option<(f32, f32)> {
        let clip = self.view_projection * p.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        // NDC −1…1 to pixel centres 0…size−1 (x right, y down).
        Some((f32::midpoint(ndc.x, 1.0) * self.w - 0.5, f32::midpoint(1.0, -ndc.y) * self.h - 0.5))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ray_through_a_projected_point_passes_through_it() {
        let camera = Camera::default();
        let p = Vec3::new(1.2, -0.4, 0.7);
        let (x, y) = camera.project(p, 1280, 720).unwrap();
        let (origin, dir) = camera.ray(x, y, 1280, 720);
        let closest = origin + dir * dir.dot(p - origin);
        assert!((closest - p).length() < 1e-4, "{closest} vs {p}");
    }

    #[test]
    fn fit_frames_the_box() {
        let mut camera = Camera::default();
        camera.fit((Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 2.0)), 16.0 / 9.0);
        for corner in
            [Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 2.0), Vec3::new(1.0, -1.0, 2.0)]
        {
            let (x, y) = camera.project(corner, 1280, 720).unwrap();
            assert!((0.0..1280.0).contains(&x) && (0.0..720.0).contains(&y), "{corner}: {x} {y}");
        }
    }
}
