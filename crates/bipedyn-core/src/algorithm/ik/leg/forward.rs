//! The leg's accessors, [`LegIk::write_q`] and the closed-form forward kinematics.

use super::*;

impl LegIk {
    /// Which leg.
    pub fn side(&self) -> LegSide {
        self.side
    }
    /// Thigh length l4 (hip centre to knee axis), m.
    pub fn thigh(&self) -> Real {
        self.thigh
    }
    /// Shank length l5 (knee axis to ankle centre), m.
    pub fn shank(&self) -> Real {
        self.shank
    }
    /// Height of the ankle centre above the sole origin, m.
    pub fn ankle_height(&self) -> Real {
        self.ankle_height
    }
    /// Hip centre in the torso frame at θ1 = 0, m.
    pub fn hip_centre(&self) -> Vector3 {
        self.hip
    }
    /// Indices in `q` of the five leg joints.
    pub fn q_indices(&self) -> [usize; 5] {
        self.idx_q
    }

    /// Writes the waist angle and a solution's five angles into a full configuration `q` (length `nq` of the
    /// model the leg was read from). A non-finite waist angle or solution is [`Error::NonFinite`].
    pub fn write_q(&self, waist: Real, solution: &LegSolution, q: &mut [Real]) -> Result<()> {
        let needed = self
            .idx_q
            .iter()
            .copied()
            .max()
            .unwrap_or(0)
            .max(self.waist_idx_q)
            + 1;
        if q.len() < needed {
            return Err(Error::SizeMismatch {
                what: "q",
                expected: needed,
                got: q.len(),
            });
        }
        if !waist.is_finite() {
            return Err(Error::NonFinite {
                what: "waist",
                index: 0,
                value: waist,
            });
        }
        crate::check::finite_slice("solution.q", &solution.q)?;
        q[self.waist_idx_q] = waist;
        for k in 0..5 {
            q[self.idx_q[k]] = solution.q[k];
        }
        Ok(())
    }

    /// Rotation of the pelvis (the waist's body) by θ1, torso frame.
    #[inline]
    pub(super) fn waist_rotation(&self, waist: Real) -> Matrix3 {
        axis_angle(&self.waist_axis, waist)
    }

    /// Closed-form forward kinematics of the leg: the sole pose in the torso frame for waist angle `waist`
    /// and leg angles `q` (chain order). Equal to the model's forward kinematics (a test checks this).
    pub fn forward(&self, waist: Real, q: &[Real; 5]) -> SE3 {
        let mut g = [Angle::ZERO; 5];
        for k in 0..5 {
            g[k] = Angle::of(self.signs[k] * q[k]);
        }
        let (d, m) = self.leg_forward(&g);
        let rw = self.waist_rotation(waist);
        let ankle = rw * (self.hip + self.basis * d - self.waist_point) + self.waist_point;
        // R_sole = Rw B M Bᵀ R0 = Rw B M (R0ᵀ B)ᵀ.
        let r = rw * self.basis * m * self.r0t_basis.transpose();
        SE3::new(r, ankle - r.column(2) * self.ankle_height)
    }

    /// [`LegIk::forward`] of checked input: a non-finite `waist` is [`Error::InvalidParameter`] (`waist`), a
    /// non-finite leg angle [`Error::NonFinite`] (`leg q`, with its index).
    pub fn forward_checked(&self, waist: Real, q: &[Real; 5]) -> Result<SE3> {
        if !waist.is_finite() {
            return Err(Error::InvalidParameter {
                name: String::from("waist"),
                value: waist,
                reason: "must be finite",
            });
        }
        check_finite("leg q", q)?;
        Ok(self.forward(waist, q))
    }

    /// Ankle centre relative to the hip and `Bᵀ R R0ᵀ B`, both in leg-frame coordinates, from the geometric
    /// angles' sines and cosines (the first equations of the module docs).
    #[inline]
    pub(super) fn leg_forward(&self, g: &[Angle; 5]) -> (Vector3, Matrix3) {
        let (s2, c2) = (g[0].s, g[0].c);
        let (s3, c3) = (g[1].s, g[1].c);
        // (vx, 0, vz) = (0, 0, −l4) + Ry(g4) (0, 0, −l5); (a, 0, b) = Ry(g3) (vx, 0, vz); d = Rx(g2) (a, 0, b).
        let vx = -self.shank * g[2].s;
        let vz = -self.thigh - self.shank * g[2].c;
        let a = c3 * vx + s3 * vz;
        let b = -s3 * vx + c3 * vz;
        let d = Vector3::new(a, -s2 * b, c2 * b);
        // Rx(g2) Ry(σ) Rx(g6), written out.
        let sigma = g[1].add(g[2]).add(g[3]);
        let (ss, cs) = (sigma.s, sigma.c);
        let (s6, c6) = (g[4].s, g[4].c);
        let m = Matrix3::new(
            cs,
            ss * s6,
            ss * c6,
            s2 * ss,
            c2 * c6 - s2 * cs * s6,
            -c2 * s6 - s2 * cs * c6,
            -c2 * ss,
            s2 * c6 + c2 * cs * s6,
            -s2 * s6 + c2 * cs * c6,
        );
        (d, m)
    }
}
