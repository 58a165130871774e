//! The full-pose solve: [`LegIk::solve`], [`LegIk::solve_branch`] and their steps (module docs, "Solution"
//! and "Limits").

use super::*;

impl LegIk {
    pub(super) fn check_waist(waist: Real) -> Result<()> {
        check_finite("waist", &[waist])
    }

    /// The target in leg-frame coordinates (pelvis aligned, relative to the hip).
    pub(super) fn leg_target(&self, waist: Real, p: &Vector3, r: &Matrix3) -> LegTarget {
        let rwt = self.waist_rotation(waist).transpose();
        let bt = self.basis.transpose();
        let normal = r.column(2).into_owned();
        let ankle = p + normal * self.ankle_height;
        let aligned = |x: &Vector3| rwt * (x - self.waist_point) + self.waist_point;
        let d = bt * (aligned(&ankle) - self.hip);
        let sole = bt * (aligned(p) - self.hip);
        let m = bt * rwt * r * self.r0t_basis;
        let n = bt * (rwt * normal);
        LegTarget { d, m, n, sole }
    }

    /// The two hip roll angles (geometric) for the ankle vector `d`, or `None` if the ankle is on the hip
    /// roll axis.
    pub(super) fn hip_roll(&self, d: &Vector3) -> Option<[Angle; 2]> {
        let rho = sqrt(d.y * d.y + d.z * d.z);
        if rho <= 1e-6 * (self.thigh + self.shank) {
            return None;
        }
        let g2 = Angle::from_sc(d.y, -d.z);
        Some([g2, g2.plus_pi()])
    }

    /// The hip roll angle (geometric) for a full pose. The position gives `(d_y, −d_z) ∝ (sin g2, cos g2)`
    /// with an error ~ε|d|/ρ (ρ the ankle's distance from the hip roll axis), the orientation
    /// `M = Rx(g2) Ry(σ) Rx(g6)` gives `(M₁₀, −M₂₀) = sin σ (sin g2, cos g2)` with an error ~ε/|sin σ|. When the
    /// two agree (a consistent target) their sum is used, accurate to ~ε/(ρ/|d| + |sin σ|) everywhere; when they
    /// disagree the position alone is used, so that the position is met exactly and the orientation error
    /// reports the inconsistency. Returns the first branch `g2` (the second is `g2 + π`).
    pub(super) fn hip_roll_full(&self, d: &Vector3, m: &Matrix3) -> Result<Base> {
        // The position's direction unnormalised, `p = (d_y, −d_z)` (length ρ); only its comparisons with the
        // orientation's `o` need scale, so they are made on squares, and the one square root (|d|) is taken in
        // the usual case, where `|d| (p/|d| ± o)` is the direction: two long-latency operations fewer on the way
        // to the hip roll.
        let d2 = d.norm_squared();
        let (py, pz) = (d.y, -d.z);
        let (oy, oz) = (m[(1, 0)], -m[(2, 0)]);
        let np2 = py * py + pz * pz;
        let no2 = oy * oy + oz * oz;
        let cross = py * oz - pz * oy;
        let (vy, vz) = if d2 <= 0.0 || d2.is_nan() || np2 < 1e-12 * d2 {
            // Ankle (nearly) on the hip roll axis (ρ < 1e-6 |d|): the orientation decides.
            if no2 < 1e-18 {
                return Err(Error::Singular {
                    what: format!(
                        "{} leg IK: ankle centre on the hip roll axis with the hip and ankle roll axes \
                         aligned; only the sum of the two roll angles is determined",
                        self.side.as_str()
                    ),
                });
            }
            (oy, oz)
        } else if no2 < 1e-18 || cross * cross > 1e-14 * np2 * no2 {
            // The two disagree by more than 1e-7 rad: the position alone.
            (py, pz)
        } else {
            let dn = sqrt(d2);
            let sign = if py * oy + pz * oz >= 0.0 { 1.0 } else { -1.0 };
            (py + sign * oy * dn, pz + sign * oz * dn)
        };
        Ok(Base::from_sc(vy, vz))
    }

    /// The planar two-link problem for the ankle vector in the sagittal plane (`w = Rx(−g2) d`): the direction
    /// β of `u = −w`, the angle γ between `u` and the thigh, and the knee angle `g4 ≥ 0`, so that the knee
    /// branches are `(g3, g4) = (β − γ, g4)` and `(β + γ, −g4)`.
    pub(super) fn pitch_geometry(&self, w: &Vector3) -> Result<[Base; 3]> {
        let (l4, l5) = (self.thigh, self.shank);
        let (ux, uz) = (-w.x, -w.z);
        let r2 = ux * ux + uz * uz;
        let mut c4 = (r2 - l4 * l4 - l5 * l5) * self.inv_2l4l5;
        let mut clamped = false;
        if !c4.is_finite() {
            return Err(Error::Unreachable {
                reason: format!("{} leg: non-finite ankle position", self.side.as_str()),
            });
        }
        if c4 > 1.0 {
            if c4 > 1.0 + REACH_TOLERANCE {
                return Err(Error::Unreachable {
                    reason: format!(
                        "{} leg: ankle centre {:.6} m from the hip, beyond the leg's reach l4 + l5 = {:.6} m",
                        self.side.as_str(),
                        sqrt(r2),
                        l4 + l5
                    ),
                });
            }
            c4 = 1.0;
            clamped = true;
        } else if c4 < -1.0 {
            if c4 < -1.0 - REACH_TOLERANCE {
                return Err(Error::Unreachable {
                    reason: format!(
                        "{} leg: ankle centre {:.6} m from the hip, closer than |l4 − l5| = {:.6} m",
                        self.side.as_str(),
                        sqrt(r2),
                        abs(l4 - l5)
                    ),
                });
            }
            c4 = -1.0;
            clamped = true;
        }
        let s4 = sqrt((1.0 - c4) * (1.0 + c4));
        let g4 = Base {
            raw: [s4, c4],
            trig: Trig { s: s4, c: c4 },
        };
        // u = (l4 + l5 cos g4) e(g3) + l5 sin g4 e(g3 + π/2) with e(a) = (sin a, cos a) in (x, z).
        let (gs, gc) = (l5 * s4, l4 + l5 * c4);
        if clamped || r2 <= 0.0 || r2.is_nan() {
            return Ok([Base::from_sc(ux, uz), Base::from_sc(gs, gc), g4]);
        }
        // |(l5 sin g4, l4 + l5 cos g4)|² = l4² + l5² + 2 l4 l5 cos g4 = |u|² by the definition of cos g4 (to
        // rounding, unless clamped): one norm for β and γ.
        let inv = 1.0 / sqrt(r2);
        let beta = Base {
            raw: [ux, uz],
            trig: Trig {
                s: ux * inv,
                c: uz * inv,
            },
        };
        let gamma = Base {
            raw: [gs, gc],
            trig: Trig {
                s: gs * inv,
                c: gc * inv,
            },
        };
        Ok([beta, gamma, g4])
    }

    /// Both knee branches `[g3, g4]` from [`LegIk::pitch_geometry`], the one with θ_knee = s4 g4 ≥ 0 first.
    #[inline]
    pub(super) fn knee_branches<A: AngleOps>(&self, beta: A, gamma: A, g4: A) -> [[A; 2]; 2] {
        let plus = [beta.sub(gamma), g4];
        let minus = [beta.add(gamma), g4.neg()];
        if self.signs[2] > 0.0 {
            [plus, minus]
        } else {
            [minus, plus]
        }
    }

    /// Builds a solution from geometric angles: joint angles, limits, pose errors.
    pub(super) fn finish(
        &self,
        mut g: [Angle; 5],
        target: &LegTarget,
        full_pose: bool,
    ) -> LegSolution {
        let mut s = LegSolution::EMPTY;
        let mut within = true;
        for k in 0..5 {
            let wrapped = wrap(self.signs[k] * g[k].a);
            let (a, fit) = fit_limits(wrapped, self.lower[k], self.upper[k]);
            if fit == Fit::Clamped {
                g[k] = Angle::of(self.signs[k] * a);
            }
            s.q[k] = a;
            s.out_of_limits[k] = fit == Fit::Outside;
            within &= fit != Fit::Outside;
        }
        s.within_limits = within;
        let (d, m) = self.leg_forward(&g);
        let n = m.column(2).into_owned();
        let sole = d - n * self.ankle_height;
        s.position_error = (sole - target.sole).norm();
        // Angles from chords: ‖A − B‖_F = 2√2 sin(θ/2) for rotations, |n − n*| = 2 sin(θ/2) for unit vectors.
        s.orientation_error = if full_pose {
            angle_from_chord((m - target.m).norm() * crate::math::consts::FRAC_1_SQRT_2)
        } else {
            angle_from_chord((n - target.n).norm())
        };
        s
    }

    pub(super) fn check_target(p: &Vector3, r: &Matrix3) -> Result<()> {
        check_finite("target.translation", p.as_slice())?;
        check_finite("target.rotation", r.as_slice())?;
        let e = (r.transpose() * r - Matrix3::identity()).abs().max();
        if e > 1e-6 || r.determinant() < 0.0 {
            return Err(Error::InvalidParameter {
                name: String::from("target.rotation"),
                value: e,
                reason: "must be a rotation matrix (orthonormal to 1e-6, determinant +1)",
            });
        }
        Ok(())
    }

    /// All solutions for the sole pose `target` (torso frame) at waist angle `waist` (rad, used as given, not
    /// checked against its limits), up to four (2 hip roll × 2 knee branches; see [`LegIkSolutions`] for the
    /// order).
    ///
    /// Errors: [`Error::NonFinite`] / [`Error::InvalidParameter`] for a bad waist or target (rotation not
    /// orthonormal to 1e-6); [`Error::Unreachable`] when the ankle centre is beyond the leg's reach or closer
    /// to the hip than `|l4 − l5|`, or when the target orientation is not one the leg can produce at that
    /// position (the foot yaw about the sole normal, see the module docs) — the reason gives the angle;
    /// [`Error::Singular`] when the ankle centre lies on the hip roll axis and the sole is parallel to the
    /// hip roll axis too (hip and ankle roll then share one axis and only their sum is determined).
    pub fn solve(&self, waist: Real, target: &SE3) -> Result<LegIkSolutions> {
        Self::check_waist(waist)?;
        Self::check_target(&target.translation, &target.rotation)?;
        let t = self.leg_target(waist, &target.translation, &target.rotation);
        let angles = self.full_pose_bases(&t.d, &t.m)?.angles();
        let mut out = LegIkSolutions::EMPTY;
        for branch in 0..4 {
            out.push(self.finish(self.branch_of(angles, branch), &t, true));
        }
        self.check_pose_errors(&out.solutions[0])?;
        Ok(out)
    }

    /// Only the solution of [`LegIk::solve`] with index `branch` in the order of [`LegIkSolutions`] (0–3:
    /// hip roll branch `branch / 2`, knee branch `branch % 2`), bit for bit the same, for callers that
    /// follow one branch along a trajectory (a quarter of the work). Errors as [`LegIk::solve`], judged on
    /// this solution's pose errors, and [`Error::IndexOutOfRange`] for `branch > 3`.
    pub fn solve_branch(&self, waist: Real, target: &SE3, branch: usize) -> Result<LegSolution> {
        check_branch(branch)?;
        Self::check_waist(waist)?;
        Self::check_target(&target.translation, &target.rotation)?;
        let t = self.leg_target(waist, &target.translation, &target.rotation);
        let angles = self.full_pose_bases(&t.d, &t.m)?.angles();
        let s = self.finish(self.branch_of(angles, branch), &t, true);
        self.check_pose_errors(&s)?;
        Ok(s)
    }

    /// The angles of [`LegIk::solve`] before any arc tangent: the hip roll `g2` from the target, then
    /// `Rx(−g2) R_sole R0ᵀ = Ry(σ) Rx(g6)` gives `g6` and `σ` (row 1 of `Ry(σ) Rx(g6)` is `(0, cos g6,
    /// −sin g6)`, column 0 is `(cos σ, 0, −sin σ)`), and the planar problem in `w = Rx(−g2) d` gives β, γ
    /// and the knee.
    pub(super) fn full_pose_bases(&self, d: &Vector3, m: &Matrix3) -> Result<Bases> {
        let g2 = self.hip_roll_full(d, m)?;
        let (s2, c2) = (g2.trig.s, g2.trig.c);
        // Rx(−g2) = [[1, 0, 0], [0, c, s], [0, −s, c]] applied to d and to the needed entries of m.
        let w = Vector3::new(d.x, c2 * d.y + s2 * d.z, -s2 * d.y + c2 * d.z);
        let (rp11, rp12) = (
            c2 * m[(1, 1)] + s2 * m[(2, 1)],
            c2 * m[(1, 2)] + s2 * m[(2, 2)],
        );
        let (rp00, rp20) = (m[(0, 0)], -s2 * m[(1, 0)] + c2 * m[(2, 0)]);
        let g6 = Base::from_sc(-rp12, rp11);
        let sigma = Base::from_sc(-rp20, rp00);
        let [beta, gamma, g4] = self.pitch_geometry(&w)?;
        Ok(Bases([g2, g6, sigma, beta, gamma, g4]))
    }

    /// The five geometric angles of branch `branch` (0–3) from the base angles `[g2, g6, σ, β, γ, g4]`. The
    /// second hip roll branch g2 + π: Rx(−π) negates rows 1 and 2 of w and of the rotation, so β → π − β,
    /// g6 → g6 + π and σ → −σ (Rx(π) Ry(σ) Rx(g6) = Ry(−σ) Rx(g6 + π)). Generic so that the sines and
    /// cosines ([`Trig`]) and the angles ([`Angle`]) go through the same operations, bit for bit.
    #[inline]
    pub(super) fn branch_of<A: AngleOps>(&self, base: [A; 6], branch: usize) -> [A; 5] {
        let [g2, g6, sigma, beta, gamma, g4] = base;
        let (g2, beta, g6, sigma) = if branch < 2 {
            (g2, beta, g6, sigma)
        } else {
            (g2.plus_pi(), beta.pi_minus(), g6.plus_pi(), sigma.neg())
        };
        let [g3, g4] = self.knee_branches(beta, gamma, g4)[branch % 2];
        let g5 = sigma.sub(g3).sub(g4);
        [g2, g3, g4, g5, g6]
    }

    /// The pose-error checks of [`LegIk::solve`] on one solution.
    pub(super) fn check_pose_errors(&self, s: &LegSolution) -> Result<()> {
        if s.orientation_error.is_nan() || s.orientation_error > self.orientation_tolerance {
            return Err(Error::Unreachable {
                reason: format!(
                    "{} leg: the target sole orientation is {:.3e} rad from the nearest the leg reaches at \
                     that position (the foot yaw about the sole normal is fixed by the other five \
                     constraints; use solve_normal to leave it free)",
                    self.side.as_str(),
                    s.orientation_error
                ),
            });
        }
        if s.position_error.is_nan() || s.position_error > self.position_tolerance {
            return Err(Error::Unreachable {
                reason: format!(
                    "{} leg: the sole position is reached only to {:.3e} m",
                    self.side.as_str(),
                    s.position_error
                ),
            });
        }
        Ok(())
    }
}
