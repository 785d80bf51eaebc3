//! Software rendering: egocentric RGB (u8), depth (f32 metres, planar) and
//! instance ids (u32, `ObjectId::instance`, 0 = nothing) in one pass, plus a
//! top-down map for people. Pure functions of the world and the camera.

use crate::geom::Vec3;
use crate::world::{Agent, World};

/// Default egocentric resolution (TEACh models use 300 x 300).
pub const DEFAULT_RES: usize = 300;
/// Horizontal and vertical field of view (degrees).
pub const FOV_DEG: f32 = 90.0;

/// A pinhole camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub eye: Vec3,
    /// Heading in degrees (0 looks along +z, 90 along +x).
    pub yaw_deg: f32,
    /// Pitch in degrees, positive looks down.
    pub pitch_deg: f32,
    /// Vertical field of view in degrees.
    pub fov_deg: f32,
    /// Image width in pixels.
    pub width: usize,
    /// Image height in pixels.
    pub height: usize,
}

impl Camera {
    /// The agent's egocentric camera at the given resolution.
    pub fn egocentric(agent: &Agent, width: usize, height: usize) -> Camera {
        Camera {
            eye: agent.eye(),
            yaw_deg: agent.heading as f32,
            pitch_deg: agent.pitch as f32,
            fov_deg: FOV_DEG,
            width,
            height,
        }
    }
    /// Unit vectors (forward, right, up) of the camera.
    pub fn basis(&self) -> (Vec3, Vec3, Vec3) {
        let (y, p) = (self.yaw_deg.to_radians(), self.pitch_deg.to_radians());
        let fwd = Vec3::new(y.sin() * p.cos(), -p.sin(), y.cos() * p.cos());
        let right = Vec3::new(y.cos(), 0.0, -y.sin());
        let up = right.cross(fwd);
        (fwd, right, up)
    }
    /// The world-space ray (origin, unit direction) through relative image point (x, y),
    /// x = column / width, y = row / height.
    pub fn ray(&self, x: f32, y: f32) -> (Vec3, Vec3) {
        let (fwd, right, up) = self.basis();
        let t = (self.fov_deg.to_radians() * 0.5).tan();
        let aspect = self.width as f32 / self.height as f32;
        let sx = (2.0 * x - 1.0) * t * aspect;
        let sy = (1.0 - 2.0 * y) * t;
        (self.eye, (fwd + right * sx + up * sy).normalized())
    }
}

/// A rendered frame. Row-major, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// RGB bytes, 3 per pixel.
    pub rgb: Vec<u8>,
    /// Planar depth in metres (distance along the view axis); `f32::INFINITY` where nothing.
    pub depth: Vec<f32>,
    /// Instance ids (`ObjectId::instance`), 0 where nothing.
    pub instance: Vec<u32>,
}

/// Renders the world from a camera.
pub fn render(world: &World, camera: &Camera) -> Frame {
    let _ = (world, camera);
    todo!("renderer")
}

/// Renders only the pixels of rectangle [x0, x1) x [y0, y1) of the camera's image
/// (depth and instance ids; `rgb` may be left empty). The returned frame is the
/// rectangle's size; pixel (i, j) of it is pixel (x0 + i, y0 + j) of the full image.
pub fn render_region(
    world: &World,
    camera: &Camera,
    x0: usize,
    y0: usize,
    x1: usize,
    y1: usize,
) -> Frame {
    let _ = (world, camera, x0, y0, x1, y1);
    todo!("renderer region")
}
