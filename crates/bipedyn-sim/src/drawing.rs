//! Planar drawing geometry of the walkers and the step bookkeeping of a drawn walk: named points in the
//! world frame (x forward and horizontal, y up), computed here so that plots (Python's `bipedyn.plot`, the
//! CLI) only place what the simulator computed.
//!
//! The stance contact sits at arc position `contact` along the slope: the sum of the lengths of the steps
//! before, plus the roll of a round foot within the step, `r (q1_start − q1)` ([`walk_drawn`]).

use alloc::string::String;
use alloc::vec::Vec;

use crate::control::Controller;
use crate::error::Result;
use crate::hybrid::Output;
use crate::math::{cos, sin, sin_cos, SVec};
use crate::stride::{walk, StrideOptions, Walk};
use crate::walkers::{Biped, CompassGait, RimlessWheel, SimplestWalker, Walker};

/// Names of the drawing points of the legged walkers (state q1, u1, q3, u3), in the order of
/// [`Geometry::points`].
pub const LEGGED_POINTS: [&str; 9] = [
    "stance_contact",
    "stance_foot_centre",
    "stance_ankle",
    "hip",
    "swing_ankle",
    "swing_foot_centre",
    "swing_foot_bottom",
    "stance_leg_com",
    "swing_leg_com",
];

/// Drawing geometry of a walker.
pub trait Geometry<const N: usize>: Walker<N> {
    /// Rolling radius of the feet (the stance contact moves by `r (q1_start − q1)` along the ground).
    fn foot_radius(&self) -> f64 {
        0.0
    }
    /// The drawing points (world frame) at state `x` with the stance contact at arc position `contact`
    /// along the slope, named by [`Geometry::point_names`].
    fn points(&self, x: &SVec<N>, contact: f64) -> Vec<[f64; 2]>;
    /// The names of the drawing points.
    fn point_names(&self) -> Vec<String>;
}

/// [`Geometry::points`] with its inputs checked: a non-finite state entry is [`crate::Error::NonFinite`], a
/// non-finite `contact` [`crate::Error::InvalidParameter`].
pub fn points_checked<W: Geometry<N>, const N: usize>(
    w: &W,
    x: &SVec<N>,
    contact: f64,
) -> Result<Vec<[f64; 2]>> {
    crate::error::check_state("x", x.as_slice())?;
    crate::error::finite("contact", contact)?;
    Ok(w.points(x, contact))
}

/// Slope frame (x down the slope, y normal) → world (x horizontal forward, y up): rotation by −γ.
pub fn to_world(gamma: f64, p: [f64; 2]) -> [f64; 2] {
    let (s, c) = sin_cos(gamma);
    [c * p[0] + s * p[1], -s * p[0] + c * p[1]]
}

/// Lengths of a legged walker's drawing: leg length `l` (hip to ankle), foot-centre offset `d` beyond the
/// ankle, foot radius `r`, centre of mass `c` from the hip along the leg and `w` forward of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegGeometry {
    /// Hip to ankle.
    pub l: f64,
    /// Ankle to foot-circle centre, along the leg.
    pub d: f64,
    /// Foot radius.
    pub r: f64,
    /// Leg centre of mass from the hip, along the leg.
    pub c: f64,
    /// Leg centre of mass forward of the leg line.
    pub w: f64,
}

impl LegGeometry {
    /// The points of [`LEGGED_POINTS`] on slope `gamma` at state `x` (q1, u1, q3, u3), stance contact at
    /// arc position `contact`.
    pub fn points(&self, gamma: f64, x: &SVec<4>, contact: f64) -> Vec<[f64; 2]> {
        let ld = self.l + self.d;
        let (q1, q3) = (x[0], x[2]);
        // Unit vector from the hip down the stance leg, and its forward normal (slope frame).
        let (s1, c1) = sin_cos(q1);
        let (sp, cp) = sin_cos(q1 - q3);
        let down_st = [s1, -c1];
        let down_sw = [sp, -cp];
        let fwd = |dv: [f64; 2]| [-dv[1], dv[0]]; // rotate +90°: forward of the leg direction
        let contact_pt = [contact, 0.0];
        let centre = [contact, self.r];
        let hip = [centre[0] - ld * down_st[0], centre[1] - ld * down_st[1]];
        let along = |dv: [f64; 2], k: f64| [hip[0] + k * dv[0], hip[1] + k * dv[1]];
        let ankle_st = along(down_st, self.l);
        let ankle_sw = along(down_sw, self.l);
        let centre_sw = along(down_sw, ld);
        let low_sw = [centre_sw[0], centre_sw[1] - self.r];
        let com = |dv: [f64; 2]| {
            let f = fwd(dv);
            [
                hip[0] + self.c * dv[0] + self.w * f[0],
                hip[1] + self.c * dv[1] + self.w * f[1],
            ]
        };
        [
            contact_pt,
            centre,
            ankle_st,
            hip,
            ankle_sw,
            centre_sw,
            low_sw,
            com(down_st),
            com(down_sw),
        ]
        .iter()
        .map(|p| to_world(gamma, *p))
        .collect()
    }
}

fn legged_names() -> Vec<String> {
    LEGGED_POINTS.iter().map(|s| String::from(*s)).collect()
}

impl Geometry<4> for SimplestWalker {
    fn points(&self, x: &SVec<4>, contact: f64) -> Vec<[f64; 2]> {
        // Unit legs, the foot masses at the leg ends.
        let g = LegGeometry {
            l: 1.0,
            d: 0.0,
            r: 0.0,
            c: 1.0,
            w: 0.0,
        };
        g.points(self.params().gamma, x, contact)
    }
    fn point_names(&self) -> Vec<String> {
        legged_names()
    }
}

impl Geometry<4> for CompassGait {
    fn points(&self, x: &SVec<4>, contact: f64) -> Vec<[f64; 2]> {
        let p = self.params();
        let g = LegGeometry {
            l: p.a + p.b,
            d: 0.0,
            r: 0.0,
            c: p.b,
            w: 0.0,
        };
        g.points(p.gamma, x, contact)
    }
    fn point_names(&self) -> Vec<String> {
        legged_names()
    }
}

impl<C: Controller> Geometry<4> for Biped<C> {
    fn foot_radius(&self) -> f64 {
        self.params().r
    }
    fn points(&self, x: &SVec<4>, contact: f64) -> Vec<[f64; 2]> {
        let p = self.params();
        let g = LegGeometry {
            l: p.l,
            d: p.d,
            r: p.r,
            c: p.c,
            w: p.w,
        };
        g.points(p.gamma, x, contact)
    }
    fn point_names(&self) -> Vec<String> {
        legged_names()
    }
}

impl Geometry<2> for RimlessWheel {
    /// Point 0 the contact, 1 the hub, then the end of every spoke (the stance spoke first).
    fn points(&self, x: &SVec<2>, contact: f64) -> Vec<[f64; 2]> {
        let p = self.params();
        let hub = [contact - p.l * sin(x[0]), p.l * cos(x[0])];
        let mut out = alloc::vec![[contact, 0.0], hub];
        for k in 0..p.spokes {
            let a = x[0] + 2.0 * p.alpha() * k as f64;
            out.push([hub[0] + p.l * sin(a), hub[1] - p.l * cos(a)]);
        }
        out.iter().map(|q| to_world(p.gamma, *q)).collect()
    }
    /// `contact`, `hub`, then `spoke0`, `spoke1`, …
    fn point_names(&self) -> Vec<String> {
        let mut v = alloc::vec![String::from("contact"), String::from("hub")];
        for k in 0..self.params().spokes {
            v.push(alloc::format!("spoke{k}"));
        }
        v
    }
}

/// A recorded walk with its drawing: per sample the step it belongs to, the stance contact's arc position
/// and the drawing points.
#[derive(Clone, Debug)]
pub struct DrawnWalk<const N: usize> {
    /// The walk.
    pub walk: Walk<N>,
    /// Per sample: the step it belongs to (0 before the first heel strike).
    pub step_index: Vec<usize>,
    /// Per sample: the stance contact's arc position along the slope.
    pub contact: Vec<f64>,
    /// Per sample: the drawing points ([`Geometry::points`]).
    pub points: Vec<Vec<[f64; 2]>>,
}

/// [`walk`] with its drawing. A sample at (or after) the k-th heel strike, on the post-jump side, belongs to
/// step k + 1 (the pre-jump side is the sample just before its post-jump twin at the same time); the contact
/// of step k + 1 is the sum of the first k step lengths, and within a step a round foot rolls it on by
/// `r (q1_start − q1)`.
pub fn walk_drawn<W: Geometry<N>, const N: usize>(
    w: &W,
    x0: &SVec<N>,
    n_steps: usize,
    output: Output,
    opts: &StrideOptions,
) -> Result<DrawnWalk<N>> {
    let walk = walk(w, x0, n_steps, output, opts)?;
    let r = w.foot_radius();
    let tr = &walk.trajectory;
    let n = tr.t.len();
    let mut points = Vec::new();
    crate::error::try_reserve(&mut points, n, "drawing points")?;
    let mut step_index = Vec::new();
    crate::error::try_reserve(&mut step_index, n, "step indices")?;
    let mut contact = Vec::new();
    crate::error::try_reserve(&mut contact, n, "contact positions")?;
    let mut k = 0usize;
    let mut base = 0.0;
    let mut q1_start = x0[0];
    for (i, (&t, x)) in tr.t.iter().zip(&tr.x).enumerate() {
        while k < walk.steps.len() && t >= walk.steps[k].t_strike {
            let post_jump = t > walk.steps[k].t_strike || (i + 1 >= n || tr.t[i + 1] != t);
            if !post_jump {
                break;
            }
            base += walk.steps[k].step_length;
            q1_start = walk.steps[k].x[0];
            k += 1;
        }
        let c = base + r * (q1_start - x[0]);
        step_index.push(k);
        contact.push(c);
        points.push(w.points(x, c));
    }
    Ok(DrawnWalk {
        walk,
        step_index,
        contact,
        points,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::walkers::{BipedParams, PassiveBiped, RimlessParams};

    fn close(a: [f64; 2], b: [f64; 2]) -> bool {
        (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12
    }

    #[test]
    fn legged_points_are_named_and_placed() {
        let w = SimplestWalker::new(crate::walkers::SimplestParams { gamma: 0.0 }).unwrap();
        let x = SVec::<4>::new(0.2, -0.2, 0.4, 0.0);
        let p = w.points(&x, 0.5);
        let names = w.point_names();
        assert_eq!(p.len(), names.len());
        let at = |n: &str| p[names.iter().position(|s| s == n).unwrap()];
        // Flat ground: the hip one leg length above and behind the contact.
        assert!(close(at("stance_contact"), [0.5, 0.0]));
        assert!(close(at("hip"), [0.5 - 0.2f64.sin(), 0.2f64.cos()]));
        // The swing leg at q1 − q3 = −0.2 from the normal.
        assert!(close(
            at("swing_ankle"),
            [at("hip")[0] - 0.2f64.sin(), at("hip")[1] - 0.2f64.cos()]
        ));
        // Point masses at the feet: the leg centres of mass are the ankles.
        assert!(close(at("stance_leg_com"), at("stance_ankle")));
    }

    #[test]
    fn the_slope_rotates_the_drawing() {
        let g = 0.1;
        let w = SimplestWalker::new(crate::walkers::SimplestParams { gamma: g }).unwrap();
        let x = SVec::<4>::zeros();
        let p = w.points(&x, 1.0);
        // The contact 1 down the slope is cos γ forward and sin γ lower.
        assert!(close(p[0], [g.cos(), -g.sin()]));
        assert!(close(to_world(g, [0.0, 1.0]), [g.sin(), g.cos()]));
    }

    #[test]
    fn rimless_points_are_hub_and_spokes() {
        let w = RimlessWheel::new(RimlessParams::default()).unwrap();
        let x = SVec::<2>::new(0.1, -0.5);
        let p = w.points(&x, 0.0);
        let names = w.point_names();
        assert_eq!(p.len(), 2 + w.params().spokes as usize);
        assert_eq!(names.len(), p.len());
        assert_eq!(names[1], "hub");
        assert_eq!(names[2], "spoke0");
        // The stance spoke ends at the contact.
        assert!(close(p[2], p[0]));
    }

    #[test]
    fn a_drawn_walk_counts_steps_and_moves_the_contact() {
        let w = PassiveBiped::passive(BipedParams::default()).unwrap();
        let opts = StrideOptions::default();
        let g = crate::stride::fixed_point(
            &w,
            &w.guess(),
            &crate::stride::FixedPointOptions::default(),
            &opts,
        )
        .unwrap();
        let d = walk_drawn(&w, &g.x, 3, Output::Every(0.05), &opts).unwrap();
        let n = d.walk.trajectory.t.len();
        assert_eq!(d.step_index.len(), n);
        assert_eq!(d.contact.len(), n);
        assert_eq!(d.points.len(), n);
        assert_eq!(d.walk.steps.len(), 3);
        assert_eq!(d.step_index[0], 0);
        assert_eq!(*d.step_index.last().unwrap(), 3);
        assert!(d
            .step_index
            .windows(2)
            .all(|s| s[1] == s[0] || s[1] == s[0] + 1));
        // Point feet: the contact jumps by one step length at each heel strike and stays put in between.
        let len: f64 = d.walk.steps.iter().map(|s| s.step_length).sum();
        assert!((d.contact[n - 1] - len).abs() < 1e-12);
        for (i, &k) in d.step_index.iter().enumerate() {
            let before: f64 = d.walk.steps[..k].iter().map(|s| s.step_length).sum();
            assert!((d.contact[i] - before).abs() < 1e-12);
        }
    }
}
