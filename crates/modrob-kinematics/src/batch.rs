//! Forward kinematics of many postures at once (`TreeRobotKinematics`, 5.1.3, over a
//! batch): the poses of [`forward_kinematics`] or [`end_link_kinematics`] for every
//! row of a row-major array of postures, written as row-major 4 × 4 homogeneous
//! matrices (what numpy holds, and what `modrob fk` prints).
//!
//! The postures are taken [`LANES`] at a time, structure of arrays: every entry of
//! a pose is an array of one value per posture, every joint of the model's
//! breadth-first order is applied to all the lanes of a block before the next, and
//! the joint rotations' sines and cosines come from [`sin_cos_lanes`], so that the
//! compiler keeps the lanes in SIMD registers: AVX2 where the processor has it
//! (chosen at run time by `pulp`), else SSE2, the x86-64 baseline. The arithmetic of each lane is that of the
//! one-posture functions, operation for operation, with no fused multiply-add: the
//! poses are theirs to the bit (negative zeros written as positive ones, as
//! `modrob fk` prints them). The base-frame twists that [`forward_kinematics`] also
//! fills, for the Jacobians, are not computed.
//!
//! [`forward_kinematics`]: crate::forward_kinematics
//! [`end_link_kinematics`]: crate::end_link_kinematics
//! [`sin_cos_lanes`]: crate::trig::sin_cos_lanes

// Index loops over the lanes of several arrays at once are what the compiler
// vectorises.
#![allow(clippy::needless_range_loop)]

use crate::error::KinematicsError;
use crate::model::{finite_joint_values, Fixed, Model, ScrewFrame};
use crate::trig::sin_cos_lanes;

/// Postures evaluated together, one per lane of every array of a block.
pub const LANES: usize = 4;

/// One value per posture of a block.
type Lanes = [f64; LANES];

/// Which poses [`forward_kinematics_many`] writes for every posture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Links {
    /// Every link's pose, link by link ([`crate::forward_kinematics`]): `16 ·
    /// link_count` numbers a posture.
    All,
    /// The pose of one 0-based link, along its path from the base alone
    /// ([`crate::end_link_kinematics`]): 16 numbers a posture.
    One(usize),
}

/// A pose for every posture of a block: rotation entries `r[row][column]` and
/// translation `t[row]`, each one value per lane.
#[derive(Clone, Copy, Debug)]
struct Block {
    r: [[Lanes; 3]; 3],
    t: [Lanes; 3],
}

impl Block {
    const IDENTITY: Block = Block {
        r: [
            [[1.0; LANES], [0.0; LANES], [0.0; LANES]],
            [[0.0; LANES], [1.0; LANES], [0.0; LANES]],
            [[0.0; LANES], [0.0; LANES], [1.0; LANES]],
        ],
        t: [[0.0; LANES]; 3],
    };

    /// `g ← g · f` ([`Fixed::apply`] lane by lane): `t + R p` summed over the columns
    /// of `R` in order, as nalgebra's product does; the rotation's columns moved
    /// and negated for a signed permutation, else `R F` summed in the same order.
    #[inline(always)]
    fn apply(&mut self, f: &Fixed) {
        let p = f.pose.translation.vector;
        let m = f.pose.rotation.matrix();
        for i in 0..3 {
            let row = &self.r[i];
            for l in 0..LANES {
                let shift = row[0][l] * p[0] + row[1][l] * p[1] + row[2][l] * p[2];
                self.t[i][l] += shift;
            }
        }
        match f.permutation() {
            Some(perm) => {
                for i in 0..3 {
                    let old = self.r[i];
                    for (k, &(from, sign)) in perm.iter().enumerate() {
                        for l in 0..LANES {
                            self.r[i][k][l] = old[from][l] * sign;
                        }
                    }
                }
            }
            None => {
                for i in 0..3 {
                    let old = self.r[i];
                    for k in 0..3 {
                        for l in 0..LANES {
                            self.r[i][k][l] = old[0][l] * m[(0, k)]
                                + old[1][l] * m[(1, k)]
                                + old[2][l] * m[(2, k)];
                        }
                    }
                }
            }
        }
    }

    /// The screw `Rz(sθ) Tz(hsθ)` (or `Tz(sθ)`) of one motion in its axis frame, as
    /// `screw_motion` of [`crate::model`] applies it, for the values `q` of the
    /// motion's variable.
    #[inline(always)]
    fn screw(&mut self, m: &ScrewFrame, q: &Lanes) {
        let mut t = [0.0; LANES];
        for l in 0..LANES {
            t[l] = q[l] * m.scale;
        }
        if m.prismatic {
            for i in 0..3 {
                for l in 0..LANES {
                    self.t[i][l] += self.r[i][2][l] * t[l];
                }
            }
            return;
        }
        let (s, c) = sin_cos_lanes(&t);
        for i in 0..3 {
            let row = &mut self.r[i];
            for l in 0..LANES {
                let (x, y) = (row[0][l], row[1][l]);
                row[0][l] = c[l] * x + s[l] * y;
                row[1][l] = c[l] * y - s[l] * x;
            }
        }
        if m.pitch != 0.0 {
            for i in 0..3 {
                for l in 0..LANES {
                    self.t[i][l] += self.r[i][2][l] * (m.pitch * t[l]);
                }
            }
        }
    }

    /// Writes lane `l` as a row-major homogeneous 4 × 4 matrix into `out[..16]`,
    /// negative zeros made positive.
    #[inline(always)]
    fn write(&self, l: usize, out: &mut [f64]) {
        let out = &mut out[..16];
        for i in 0..3 {
            for k in 0..3 {
                out[4 * i + k] = self.r[i][k][l] + 0.0;
            }
            out[4 * i + 3] = self.t[i][l] + 0.0;
        }
        out[12..16].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
    }
}

/// The workspace of [`forward_kinematics_many`] for one [`Model`]: a block of poses
/// per link and a block of joint values per variable. Built once with
/// [`BatchData::new`] (one per thread); evaluating allocates nothing.
#[derive(Clone, Debug)]
pub struct BatchData {
    poses: Vec<Block>,
    q: Vec<Lanes>,
}

impl BatchData {
    /// A workspace sized for `model`.
    pub fn new(model: &Model) -> Self {
        BatchData {
            poses: vec![Block::IDENTITY; model.link_count()],
            q: vec![[0.0; LANES]; model.dof()],
        }
    }

    /// Makes this a workspace of `model` unless it is one already.
    fn fit(&mut self, model: &Model) {
        if self.poses.len() != model.link_count() || self.q.len() != model.dof() {
            *self = BatchData::new(model);
        }
    }
}

/// [`crate::forward_kinematics`] (with [`Links::All`]) or
/// [`crate::end_link_kinematics`] (with [`Links::One`]) of every posture of `qs`, a
/// row-major array of `rows` postures of `model.dof()` joint values each (AIM column
/// order), into `out`, a row-major array of `rows` times the poses of `links`, each a
/// row-major homogeneous 4 × 4 matrix. `rows` is `out.len()` over the numbers a
/// posture takes (16, or 16 per link). The same poses as the one-posture functions
/// to the bit, negative zeros made positive; see the [module docs](self).
///
/// Errors: a link out of range, `qs` not `rows` postures long
/// or `out` not a whole number of postures ([`KinematicsError::BatchLength`]), or a value that is not finite
/// ([`KinematicsError::Row`], naming the first such row); `out` is then not
/// written.
///
/// ```
/// use modrob_aim::{Aim, Catalog};
/// use modrob_kinematics::batch::{forward_kinematics_many, BatchData, Links};
/// use modrob_kinematics::{forward_kinematics, Data, Model};
/// let aim = Aim::parse("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0").unwrap();
/// let model = Model::new(&aim, &Catalog::thesis(), 0).unwrap();
/// let qs = [0.0, -0.5, 0.0, 0.3, 1.2, -2.9, 3.0, 0.1, 0.2];
/// let mut out = vec![0.0; 3 * 16];
/// let mut batch = BatchData::new(&model);
/// forward_kinematics_many(&model, &mut batch, &qs, Links::One(3), &mut out).unwrap();
/// let mut data = Data::new(&model);
/// forward_kinematics(&model, &mut data, &qs[3..6]).unwrap();
/// let g = data.poses[3].to_homogeneous();
/// for i in 0..4 {
///     for j in 0..4 {
///         assert!((out[16 + 4 * i + j] - g[(i, j)]).abs() < 1e-12);
///     }
/// }
/// ```
pub fn forward_kinematics_many(
    model: &Model,
    data: &mut BatchData,
    qs: &[f64],
    links: Links,
    out: &mut [f64],
) -> Result<(), KinematicsError> {
    let per = match links {
        Links::All => 16 * model.link_count(),
        Links::One(link) => {
            model.check_link(link)?;
            16
        }
    };
    let n = model.dof();
    let rows = out.len() / per;
    if qs.len() != rows * n || out.len() != rows * per {
        return Err(KinematicsError::BatchLength {
            values: qs.len(),
            rows,
            dof: n,
        });
    }
    if n > 0 {
        for (row, q) in qs.chunks_exact(n).enumerate() {
            finite_joint_values(q).map_err(|e| KinematicsError::Row {
                row,
                error: Box::new(e),
            })?;
        }
    }
    data.fit(model);
    // The widest vector instructions the processor has (AVX2 where present, found at
    // run time; SSE2, the x86-64 baseline, else), by pulp's safe dispatch: this crate
    // forbids the `unsafe` a `#[target_feature]` call needs. Without fused
    // multiply-adds (Rust never contracts `a * b + c`), so every width gives the
    // same bits.
    pulp::Arch::new().dispatch(Blocks {
        model,
        data,
        qs,
        links,
        out,
        per,
    });
    Ok(())
}

/// The arguments of [`blocks`], for pulp's dispatch: its `with_simd` is inlined
/// into the function compiled for the instruction set chosen (a closure would be
/// called, and compiled for the baseline).
struct Blocks<'a> {
    model: &'a Model,
    data: &'a mut BatchData,
    qs: &'a [f64],
    links: Links,
    out: &'a mut [f64],
    per: usize,
}

impl pulp::WithSimd for Blocks<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        blocks(
            self.model, self.data, self.qs, self.links, self.out, self.per,
        );
    }
}

/// The blocks of [`forward_kinematics_many`], its checks done: `per` numbers a
/// posture.
#[inline(always)]
fn blocks(
    model: &Model,
    data: &mut BatchData,
    qs: &[f64],
    links: Links,
    out: &mut [f64],
    per: usize,
) {
    let n = model.dof();
    for (b, out) in out.chunks_mut(LANES * per).enumerate() {
        let lanes = out.len() / per;
        // Transpose the block's postures into lanes (a short last block repeats
        // its last posture in the lanes it does not fill).
        for (l, lane) in (0..LANES).map(|l| (l, l.min(lanes - 1))) {
            let row = b * LANES + lane;
            for (v, q) in data.q.iter_mut().enumerate() {
                q[l] = qs[row * n + v];
            }
        }
        match links {
            Links::All => {
                all_links(model, data);
                for (l, out) in out.chunks_exact_mut(per).enumerate() {
                    for (g, out) in data.poses.iter().zip(out.chunks_exact_mut(16)) {
                        g.write(l, out);
                    }
                }
            }
            Links::One(end) => {
                let g = one_link(model, &data.q, end);
                for (l, out) in out.chunks_exact_mut(16).enumerate() {
                    g.write(l, out);
                }
            }
        }
    }
}

/// [`crate::forward_kinematics`]'s poses of one block: breadth first from the base,
/// `T_bj = T_bi A_1 ⋯` with every motion's screw and next frame.
#[inline(always)]
fn all_links(model: &Model, data: &mut BatchData) {
    let BatchData { poses, q } = data;
    poses[model.base()] = Block::IDENTITY;
    for (d, f) in model.dyads().iter().zip(&model.frames) {
        let mut g = poses[d.predecessor];
        g.apply(&f.pre);
        for (k, m) in f.motions.iter().enumerate() {
            g.screw(m, &q[d.first_variable + k]);
            if let Some(n) = &m.next {
                g.apply(n);
            }
        }
        poses[d.successor] = g;
    }
}

/// [`crate::end_link_kinematics`]'s pose of link `end` for one block: one product
/// per joint along its path (the bridges of [`Model::new`]).
#[inline(always)]
fn one_link(model: &Model, q: &[Lanes], end: usize) -> Block {
    let path = model.path(end);
    let mut g = Block::IDENTITY;
    for &k in path {
        let (d, f) = (&model.dyads()[k], &model.frames[k]);
        g.apply(&model.bridge[k]);
        let last = f.motions.len().saturating_sub(1);
        for (i, m) in f.motions.iter().enumerate() {
            g.screw(m, &q[d.first_variable + i]);
            if i < last {
                if let Some(n) = &m.next {
                    g.apply(n);
                }
            }
        }
    }
    if let Some(n) = path.last().and_then(|&k| model.frames[k].last_next()) {
        g.apply(n);
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trig::sin_cos;

    /// Every lane of `sin_cos_lanes` is `sin_cos` to the bit: the joint range, far
    /// turns, every quadrant's edges, near multiples of π/2 (where the reduction
    /// cancels once or twice) and the fallback beyond 1e5.
    #[test]
    fn sin_cos_lanes_is_sin_cos() {
        let mut xs: Vec<f64> = Vec::new();
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        for scale in [1e-9, 0.785, 1.0, 3.2, 40.0, 9e4, 2e5] {
            for _ in 0..4000 {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                xs.push((2.0 * ((state >> 11) as f64 / (1u64 << 53) as f64) - 1.0) * scale);
            }
        }
        for k in -300..=300 {
            let m = k as f64 * std::f64::consts::FRAC_PI_2;
            for d in [0.0, 1e-12, -1e-12, 1e-300, 0.785, -0.785] {
                xs.push(m + d);
            }
            for u in [1, 2, 3] {
                xs.push(f64::from_bits(m.to_bits() + u));
                xs.push(f64::from_bits(m.to_bits().saturating_sub(u)));
            }
        }
        let pi4 = std::f64::consts::FRAC_PI_4;
        xs.extend([
            0.0,
            -0.0,
            pi4,
            -pi4,
            f64::from_bits(pi4.to_bits() + 1),
            1e5,
            -1e5,
        ]);
        xs.extend([
            f64::from_bits(1e5f64.to_bits() - 1),
            1e300,
            f64::MIN_POSITIVE,
        ]);
        while !xs.len().is_multiple_of(LANES) {
            xs.push(0.5);
        }
        for x in xs.chunks_exact(LANES) {
            let x: Lanes = x.try_into().expect("LANES values");
            let (s, c) = sin_cos_lanes(&x);
            for l in 0..LANES {
                let (s0, c0) = sin_cos(x[l]);
                assert_eq!(s[l].to_bits(), s0.to_bits(), "sin {:e}", x[l]);
                assert_eq!(c[l].to_bits(), c0.to_bits(), "cos {:e}", x[l]);
            }
        }
    }
}
