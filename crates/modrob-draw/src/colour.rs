//! Colours: one per joint kind (Section 2.1), one for links and one for the base.

use modrob_aim::JointKind;

/// An sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// `#rrggbb`.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }

    /// The colour lit by `light` in `[0, 1]` (0 black, 1 the colour itself), each
    /// channel rounded.
    pub fn shaded(self, light: f64) -> Rgb {
        let f = |c: u8| (f64::from(c) * light.clamp(0.0, 1.0)).round() as u8;
        Rgb(f(self.0), f(self.1), f(self.2))
    }

    /// The colour mixed with white by `t` in `[0, 1]`.
    pub fn lighter(self, t: f64) -> Rgb {
        let t = t.clamp(0.0, 1.0);
        let f = |c: u8| (f64::from(c) + (255.0 - f64::from(c)) * t).round() as u8;
        Rgb(f(self.0), f(self.1), f(self.2))
    }
}

/// Outlines and text.
pub const INK: Rgb = Rgb(0x22, 0x22, 0x22);
/// Link modules (prisms, cubes, user links).
pub const LINK: Rgb = Rgb(0xd5, 0xd8, 0xdc);
/// The base link (the reference frame of Chapter 5; a fixed base of 4.3 or link 1).
pub const BASE: Rgb = Rgb(0x5d, 0x6d, 0x7e);
/// A body that collides with another ([`crate::DrawOptions::colliding`]): pure red,
/// brighter than the R joints' red.
pub const COLLIDING: Rgb = Rgb(0xff, 0x00, 0x00);
/// Paper.
pub const PAPER: Rgb = Rgb(0xff, 0xff, 0xff);

/// The colour of a joint module of kind `kind`: R red, P blue, H purple, C orange,
/// limited R green.
///
/// ```
/// use modrob_aim::JointKind;
/// assert_eq!(modrob_draw::colour::joint(JointKind::Revolute).hex(), "#d62728");
/// ```
pub fn joint(kind: JointKind) -> Rgb {
    match kind {
        JointKind::Revolute => Rgb(0xd6, 0x27, 0x28),
        JointKind::Prismatic => Rgb(0x1f, 0x77, 0xb4),
        JointKind::Helical => Rgb(0x94, 0x67, 0xbd),
        JointKind::Cylindrical => Rgb(0xff, 0x7f, 0x0e),
        JointKind::LimitedRevolute => Rgb(0x2c, 0xa0, 0x2c),
    }
}

/// Every joint kind with its colour, in the order of [`JointKind`]'s variants: the
/// legend of a drawing.
pub fn legend() -> [(JointKind, Rgb); 5] {
    [
        JointKind::Revolute,
        JointKind::Prismatic,
        JointKind::Helical,
        JointKind::Cylindrical,
        JointKind::LimitedRevolute,
    ]
    .map(|k| (k, joint(k)))
}
