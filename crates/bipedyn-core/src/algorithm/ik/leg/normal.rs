//! The solve for a sole position and normal: [`LegIk::solve_normal`] (module docs, "The two orientation
//! components").

use super::*;

impl LegIk {
    /// All solutions for the sole position `position` and unit sole normal `normal` (the sole frame's z axis),
    /// both in the torso frame, at waist angle `waist`: up to eight (2 hip roll × 2 ankle × 2 knee branches).
    /// The foot yaw about the normal is whatever the leg gives (read it from [`LegIk::forward`]).
    ///
    /// Errors: as [`LegIk::solve`] for the reach; [`Error::InvalidParameter`] if `normal` is not a unit
    /// vector (to 1e-6); [`Error::Singular`] if the ankle centre lies on the hip roll axis (the hip roll is then
    /// free) or the normal is along the ankle pitch axis (ankle roll ±90°, the ankle pitch is then free).
    pub fn solve_normal(
        &self,
        waist: Real,
        position: &Vector3,
        normal: &Vector3,
    ) -> Result<LegIkSolutions> {
        Self::check_waist(waist)?;
        check_finite("position", position.as_slice())?;
        check_finite("normal", normal.as_slice())?;
        let len = normal.norm();
        if abs(len - 1.0) > 1e-6 {
            return Err(Error::InvalidParameter {
                name: String::from("normal"),
                value: len,
                reason: "the sole normal must be a unit vector (to 1e-6)",
            });
        }
        // Any rotation with this normal as its z axis gives the same ankle and normal.
        let r = rotation_with_z(&(normal / len));
        let t = self.leg_target(waist, position, &r);
        let [g2, g2b] = self.hip_roll(&t.d).ok_or_else(|| Error::Singular {
            what: format!(
                "{} leg IK: the ankle centre is on the hip roll axis, the hip roll is undetermined",
                self.side.as_str()
            ),
        })?;
        let r2t = g2.rx().transpose();
        let w = r2t * t.d;
        // Rx(−g2) n = Ry(σ) Rx(g6) e_z = (sin σ cos g6, −sin g6, cos σ cos g6).
        let n = r2t * t.n;
        let c6 = sqrt(n.x * n.x + n.z * n.z);
        if c6 < 1e-9 {
            return Err(Error::Singular {
                what: format!(
                    "{} leg IK: the sole normal is along the ankle pitch axis (ankle roll ±90°), the ankle \
                     pitch is undetermined",
                    self.side.as_str()
                ),
            });
        }
        let [beta, gamma, g4] = self.pitch_geometry(&w)?.map(|b| b.angle());
        // |g6| ≤ 90° (cos g6 ≥ 0) first, then the foot turned over (π − g6, σ + π). The second hip roll
        // branch negates n_y and n_z: g6 → −g6, σ → π − σ, β → π − β.
        let g6 = Angle::from_sc(-n.y, c6);
        let sigma = Angle::from_sc(n.x, n.z);
        let mut out = LegIkSolutions::EMPTY;
        for (g2, beta, g6, sigma) in [
            (g2, beta, g6, sigma),
            (g2b, beta.pi_minus(), g6.neg(), sigma.pi_minus()),
        ] {
            for (g6, sigma) in [(g6, sigma), (g6.pi_minus(), sigma.plus_pi())] {
                for [g3, g4] in self.knee_branches(beta, gamma, g4) {
                    let g5 = sigma.sub(g3).sub(g4);
                    out.push(self.finish([g2, g3, g4, g5, g6], &t, false));
                }
            }
        }
        Ok(out)
    }
}
