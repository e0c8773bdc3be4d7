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
        let base_to_world = Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
        self.world_camera() * base_to_world.matrix()
    }

    /// The rotation from a world frame with `z` up (a module assembly's, as
    /// `basePose` gives it) to camera coordinates: x to the right, y up, z towards
    /// the viewer.
    ///
    /// ```
    /// use modrob_draw::View;
    /// use nalgebra::Vector3;
    /// let r = View::Front.world_camera();
    /// assert!((r * Vector3::z() - Vector3::y()).norm() < 1e-12);
    /// ```
    pub fn world_camera(self) -> Matrix3<f64> {
        let (towards_viewer, up) = match self {
            View::Iso => (Vector3::new(1.0, -1.0, 1.0).normalize(), Vector3::z()),
            View::Front => (-Vector3::y(), Vector3::z()),
            View::Top => (Vector3::z(), Vector3::y()),
        };
        let x = up.cross(&towards_viewer).normalize();
        let y = towards_viewer.cross(&x);
        Matrix3::from_rows(&[x.transpose(), y.transpose(), towards_viewer.transpose()])
    }
}

/// The map from camera coordinates to pixels that fits a drawing's extent into
/// the picture: the same scale on both axes, centred in the picture less its
/// margins and the `bottom` strip kept for a caption and a legend.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    scale: f64,
    centre: (f64, f64),
    at: (f64, f64),
}

impl Fit {
    /// The fit of the camera-frame points `points` (their x and y) into a picture
    /// of `width × height` pixels.
    pub fn new(
        points: impl IntoIterator<Item = Vector3<f64>>,
        width: f64,
        height: f64,
        margin: f64,
        bottom: f64,
    ) -> Fit {
        let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for c in points {
            x0 = x0.min(c.x);
            x1 = x1.max(c.x);
            y0 = y0.min(c.y);
            y1 = y1.max(c.y);
        }
        if x0 > x1 {
            (x0, x1, y0, y1) = (-1.0, 1.0, -1.0, 1.0);
        }
        let (aw, ah) = (
            (width - 2.0 * margin).max(1.0),
            (height - margin - bottom).max(1.0),
        );
        Fit {
            scale: (aw / (x1 - x0).max(1e-9)).min(ah / (y1 - y0).max(1e-9)),
            centre: ((x0 + x1) / 2.0, (y0 + y1) / 2.0),
            at: (margin + aw / 2.0, margin + ah / 2.0),
        }
    }

    /// The pixel of camera-frame point `c` (y down).
    pub fn px(&self, c: &Vector3<f64>) -> (f64, f64) {
        (
            self.at.0 + (c.x - self.centre.0) * self.scale,
            self.at.1 - (c.y - self.centre.1) * self.scale,
        )
    }
}
