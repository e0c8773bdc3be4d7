//! Forward kinematics of many postures at once (`TreeRobotKinematics`, 5.1.3, over a
//! batch): the poses of [`forward_kinematics`] or [`end_link_kinematics`] for every
//! row of a row-major array of postures, written as row-major 4 × 4 homogeneous
//! matrices (what numpy holds, and what `modrob fk` prints).
//!
//! The postures are taken a SIMD register's lanes at a time, structure of arrays:
//! every entry of a pose is a register of one value per posture, every joint of the
//! model's breadth-first order is applied to all the lanes of a block before the
//! next, and the joint rotations' sines and cosines come from [`sin_cos_simd`]. The
//! vector operations are `pulp`'s, written out (not left to the compiler's
//! vectoriser, which kept the lanes in halves and spilled them), for the widest
//! instructions the processor has, chosen at run time: four lanes with AVX2 (pulp's
//! x86-64-v3), else one (the x86-64 baseline's scalar SSE2). The arithmetic of each
//! lane is that of the one-posture functions, operation for operation, with no fused
//! multiply-add, but for the products by a constant of the model that is exactly 0,
//! left out (they change no sum but the sign of a zero): the poses
//! are theirs to the bit (negative zeros written as positive ones, as `modrob fk`
//! prints them). The base-frame twists that [`forward_kinematics`] also
//! fills, for the Jacobians, are not computed.
//!
//! [`forward_kinematics`]: crate::forward_kinematics
//! [`end_link_kinematics`]: crate::end_link_kinematics
//! [`sin_cos_simd`]: crate::trig::sin_cos_simd

// Index loops over the lanes of several arrays at once are what the compiler
// vectorises.
#![allow(clippy::needless_range_loop)]

use crate::error::KinematicsError;
use crate::model::{finite_joint_values, Fixed, Model, ScrewFrame};
use crate::trig::{lanes_of, simd_of, sin_cos_simd, MAX_LANES};
use pulp::Simd;

/// The most postures evaluated together (the `f64` lanes of an AVX-512 register,
/// pulp's x86-64-v4); a block holds as many as the SIMD registers chosen at run
/// time do: four with AVX2, else one.
pub const LANES: usize = MAX_LANES;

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

/// A pose for every posture of a block, in SIMD registers of `S`: rotation entries
/// `r[row][column]` and translation `t[row]`, each one value per lane.
#[derive(Clone, Copy, Debug)]
struct Block<S: Simd> {
    r: [[S::f64s; 3]; 3],
    t: [S::f64s; 3],
}

/// A [`Block`] kept between joints ([`BatchData`]), lane arrays of [`LANES`].
#[derive(Clone, Copy, Debug)]
struct Stored {
    r: [[[f64; LANES]; 3]; 3],
    t: [[f64; LANES]; 3],
}

impl<S: Simd> Block<S> {
    #[inline(always)]
    fn identity(simd: S) -> Self {
        let (o, z) = (simd.splat_f64s(1.0), simd.splat_f64s(0.0));
        Block {
            r: [[o, z, z], [z, o, z], [z, z, o]],
            t: [z; 3],
        }
    }

    #[inline(always)]
    fn load(stored: &Stored) -> Self {
        Block {
            r: stored.r.map(|row| row.map(|x| simd_of::<S>(&x))),
            t: stored.t.map(|x| simd_of::<S>(&x)),
        }
    }

    #[inline(always)]
    fn store(&self) -> Stored {
        Stored {
            r: self.r.map(|row| row.map(lanes_of::<S>)),
            t: self.t.map(lanes_of::<S>),
        }
    }

    /// `g ← g · f` ([`Fixed::apply`] lane by lane): `t + R p` summed over the columns
    /// of `R` in order, as nalgebra's product does; the rotation's columns moved
    /// and negated for a signed permutation, else `R F` summed in the same order.
    /// Terms with a factor of exactly 0 (a constant of the model) are left out: a
    /// product by 0 of a finite value is ±0, and adding ±0 changes no sum but the
    /// sign of a zero, which [`Block::write`] makes positive.
    #[inline(always)]
    fn apply(&mut self, simd: S, f: &Fixed) {
        let v = f.pose.translation.vector;
        for i in 0..3 {
            if let Some(shift) = dot(simd, &self.r[i], [v[0], v[1], v[2]]) {
                self.t[i] = simd.add_f64s(self.t[i], shift);
            }
        }
        match f.permutation() {
            Some(perm) => {
                for row in &mut self.r {
                    let old = *row;
                    // Selected by match, not by index, so that the columns stay in
                    // registers; a product by −1 is the negation, to the bit.
                    let pick = |(from, sign): (usize, f64)| {
                        let c = match from {
                            0 => old[0],
                            1 => old[1],
                            _ => old[2],
                        };
                        if sign < 0.0 {
                            simd.neg_f64s(c)
                        } else {
                            c
                        }
                    };
                    *row = [pick(perm[0]), pick(perm[1]), pick(perm[2])];
                }
            }
            None => {
                let m = f.pose.rotation.matrix();
                let zero = simd.splat_f64s(0.0);
                for row in &mut self.r {
                    let old = *row;
                    for k in 0..3 {
                        row[k] = dot(simd, &old, [m[(0, k)], m[(1, k)], m[(2, k)]]).unwrap_or(zero);
                    }
                }
            }
        }
    }

    /// The screw `Rz(sθ) Tz(hsθ)` (or `Tz(sθ)`) of one motion in its axis frame, as
    /// `screw_motion` of [`crate::model`] applies it, for the values `q` of the
    /// motion's variable.
    #[inline(always)]
    fn screw(&mut self, simd: S, m: &ScrewFrame, q: S::f64s) {
        let t = simd.mul_f64s(q, simd.splat_f64s(m.scale));
        if m.prismatic {
            for i in 0..3 {
                self.t[i] = simd.add_f64s(self.t[i], simd.mul_f64s(self.r[i][2], t));
            }
            return;
        }
        let (s, c) = sin_cos_simd(simd, t);
        for row in &mut self.r {
            let (x, y) = (row[0], row[1]);
            row[0] = simd.add_f64s(simd.mul_f64s(c, x), simd.mul_f64s(s, y));
            row[1] = simd.sub_f64s(simd.mul_f64s(c, y), simd.mul_f64s(s, x));
        }
        if m.pitch != 0.0 {
            let ht = simd.mul_f64s(simd.splat_f64s(m.pitch), t);
            for i in 0..3 {
                self.t[i] = simd.add_f64s(self.t[i], simd.mul_f64s(self.r[i][2], ht));
            }
        }
    }

    /// Writes the first `out.len() / stride` lanes as row-major homogeneous 4 × 4
    /// matrices, lane `l` into `out[l * stride..][..16]`, negative zeros made
    /// positive.
    #[inline(always)]
    fn write(&self, simd: S, out: &mut [f64], stride: usize) {
        let z = simd.splat_f64s(0.0);
        let mut m = [[0.0; LANES]; 12];
        for i in 0..3 {
            for k in 0..3 {
                m[4 * i + k] = lanes_of::<S>(simd.add_f64s(self.r[i][k], z));
            }
            m[4 * i + 3] = lanes_of::<S>(simd.add_f64s(self.t[i], z));
        }
        for (l, out) in out.chunks_mut(stride).enumerate() {
            let out = &mut out[..16];
            for (o, e) in out.iter_mut().zip(&m) {
                *o = e[l];
            }
            out[12..16].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
        }
    }
}

/// `x₀ p₀ + x₁ p₁ + x₂ p₂` summed in order, the terms whose constant `pⱼ` is exactly 0
/// left out (the same sum but for the sign of a zero, see [`Block::apply`]); `None`
/// when every `pⱼ` is 0.
#[inline(always)]
fn dot<S: Simd>(simd: S, x: &[S::f64s; 3], p: [f64; 3]) -> Option<S::f64s> {
    let mut sum: Option<S::f64s> = None;
    for j in 0..3 {
        if p[j] != 0.0 {
            let term = simd.mul_f64s(x[j], simd.splat_f64s(p[j]));
            sum = Some(match sum {
                Some(a) => simd.add_f64s(a, term),
                None => term,
            });
        }
    }
    sum
}

/// The workspace of [`forward_kinematics_many`] for one [`Model`]: a block of poses
/// per link and a block of joint values per variable. Built once with [`BatchData::new`] (one per thread); evaluating
/// allocates nothing.
#[derive(Clone, Debug)]
pub struct BatchData {
    poses: Vec<Stored>,
    q: Vec<[f64; LANES]>,
}

impl BatchData {
    /// A workspace sized for `model`.
    pub fn new(model: &Model) -> Self {
        BatchData {
            poses: vec![
                Stored {
                    r: [[[0.0; LANES]; 3]; 3],
                    t: [[0.0; LANES]; 3],
                };
                model.link_count()
            ],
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
    // run time; one lane of the x86-64 baseline else), by pulp's safe dispatch: this
    // crate forbids the `unsafe` a `#[target_feature]` call needs. Without fused
    // multiply-adds (pulp's `mul_f64s` and `add_f64s` are separate roundings), so
    // every width gives the same bits.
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
    fn with_simd<S: pulp::Simd>(self, simd: S) {
        blocks(
            simd, self.model, self.data, self.qs, self.links, self.out, self.per,
        );
    }
}

/// The blocks of [`forward_kinematics_many`], its checks done: `per` numbers a
/// posture, `S::F64_LANES` postures a block.
#[inline(always)]
fn blocks<S: Simd>(
    simd: S,
    model: &Model,
    data: &mut BatchData,
    qs: &[f64],
    links: Links,
    out: &mut [f64],
    per: usize,
) {
    let (n, w) = (model.dof(), S::F64_LANES);
    for (b, out) in out.chunks_mut(w * per).enumerate() {
        let lanes = out.len() / per;
        // Transpose the block's postures into lanes (a short last block repeats
        // its last posture in the lanes it does not fill).
        for l in 0..w {
            let row = b * w + l.min(lanes - 1);
            for (v, &x) in qs[row * n..(row + 1) * n].iter().enumerate() {
                data.q[v][l] = x;
            }
        }
        match links {
            Links::All => {
                all_links(simd, model, data);
                for (k, g) in data.poses.iter().enumerate() {
                    Block::<S>::load(g).write(simd, &mut out[16 * k..], per);
                }
            }
            Links::One(end) => one_link(simd, model, &data.q, end).write(simd, out, 16),
        }
    }
}

/// The values of joint variable `v` of a block, one per lane.
#[inline(always)]
fn lane_values<S: Simd>(q: &[[f64; LANES]], v: usize) -> S::f64s {
    simd_of::<S>(&q[v])
}

/// [`crate::forward_kinematics`]'s poses of one block: breadth first from the base,
/// `T_bj = T_bi A_1 ⋯` with every motion's screw and next frame.
#[inline(always)]
fn all_links<S: Simd>(simd: S, model: &Model, data: &mut BatchData) {
    let BatchData { poses, q } = data;
    poses[model.base()] = Block::identity(simd).store();
    for (d, f) in model.dyads().iter().zip(&model.frames) {
        let mut g = Block::<S>::load(&poses[d.predecessor]);
        g.apply(simd, &f.pre);
        for (k, m) in f.motions.iter().enumerate() {
            let v = d.first_variable + k;
            g.screw(simd, m, lane_values::<S>(q, v));
            if let Some(n) = &m.next {
                g.apply(simd, n);
            }
        }
        poses[d.successor] = g.store();
    }
}

/// [`crate::end_link_kinematics`]'s pose of link `end` for one block: one product
/// per joint along its path (the bridges of [`Model::new`]).
#[inline(always)]
fn one_link<S: Simd>(simd: S, model: &Model, q: &[[f64; LANES]], end: usize) -> Block<S> {
    let path = model.path(end);
    let mut g = Block::identity(simd);
    for &k in path {
        let (d, f) = (&model.dyads()[k], &model.frames[k]);
        g.apply(simd, &model.bridge[k]);
        let last = f.motions.len().saturating_sub(1);
        for (i, m) in f.motions.iter().enumerate() {
            let v = d.first_variable + i;
            g.screw(simd, m, lane_values::<S>(q, v));
            if i < last {
                if let Some(n) = &m.next {
                    g.apply(simd, n);
                }
            }
        }
    }
    if let Some(n) = path.last().and_then(|&k| model.frames[k].last_next()) {
        g.apply(simd, n);
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trig::sin_cos;

    /// Every lane of `sin_cos_simd` is `sin_cos` to the bit, for `S`.
    fn lanes_agree<S: Simd>(simd: S, xs: &[f64]) {
        for x in xs.chunks_exact(S::F64_LANES) {
            let (s, c) = sin_cos_simd(simd, simd_of::<S>(x));
            let (s, c) = (lanes_of::<S>(s), lanes_of::<S>(c));
            for l in 0..S::F64_LANES {
                let (s0, c0) = sin_cos(x[l]);
                assert_eq!(s[l].to_bits(), s0.to_bits(), "sin {:e}", x[l]);
                assert_eq!(c[l].to_bits(), c0.to_bits(), "cos {:e}", x[l]);
            }
        }
    }

    /// Every lane of `sin_cos_simd` is `sin_cos` to the bit, one lane at a time and
    /// in AVX2's four (where the processor has it): the joint range, far turns,
    /// every quadrant's edges, near multiples of π/2 (where the reduction cancels
    /// once or twice) and the fallback beyond 1e5.
    #[test]
    fn sin_cos_simd_is_sin_cos() {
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
        lanes_agree(pulp::Scalar::new(), &xs);
        #[cfg(target_arch = "x86_64")]
        if let Some(simd) = pulp::x86::V3::try_new() {
            lanes_agree(simd, &xs);
        }
    }
}
