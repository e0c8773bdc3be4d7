//! Where the robot is seen from: orthographic views in the thesis' world frame.
//!
//! The thesis draws its robots in a world frame that is the base frame turned
//! half a turn about x (Example 5.14, (5.45)–(5.51); erratum 10c), so that the
//! thesis' arms, which hang along −z of their base frame, stand up. The views here
//! use that world frame with its z axis up: `front` looks along +y, `top` down
//! along −z, `iso` from the front-right-above diagonal (1, −1, 1).

use nalgebra::{Matrix3, Rotation3, Vector3};

/// A direction of view.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum View {
    /// Isometric: from the diagonal (1, −1, 1) of the world frame, z up.
    #[default]
    Iso,
    /// From the front, along +y of the world frame, z up.
    Front,
    /// From above, down −z of the world frame, y up.
    Top,
}

impl View {
    /// `iso`, `front` or `top`.
    pub fn parse(name: &str) -> Option<View> {
        match name {
            "iso" => Some(View::Iso),
            "front" => Some(View::Front),
            "top" => Some(View::Top),
            _ => None,
        }
    }

    /// The name [`View::parse`] reads.
    pub fn name(self) -> &'static str {
        match self {
            View::Iso => "iso",
            View::Front => "front",
            View::Top => "top",
        }
    }

    /// The rotation from the base frame to camera coordinates: x to the right, y
    /// up, z towards the viewer.
    ///
    /// ```
    /// use modrob_draw::View;
    /// use nalgebra::Vector3;
    /// // Seen from the front, the world's z (the base frame's −z) is up.
    /// let r = View::Front.camera();
    /// assert!((r * Vector3::new(0.0, 0.0, -1.0) - Vector3::y()).norm() < 1e-12);
    /// ```
    pub fn camera(self) -> Matrix3<f64> {
        let (towards_viewer, up) = match self {
            View::Iso => (Vector3::new(1.0, -1.0, 1.0).normalize(), Vector3::z()),
            View::Front => (-Vector3::y(), Vector3::z()),
            View::Top => (Vector3::z(), Vector3::y()),
        };
        let x = up.cross(&towards_viewer).normalize();
        let y = towards_viewer.cross(&x);
        let world_to_camera =
            Matrix3::from_rows(&[x.transpose(), y.transpose(), towards_viewer.transpose()]);
        let base_to_world = Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
        world_to_camera * base_to_world.matrix()
    }
}
