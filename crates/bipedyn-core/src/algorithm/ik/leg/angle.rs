//! Angles carried with their sines and cosines ([`Angle`], [`Trig`]), the base angles of a solution
//! ([`Base`], [`Bases`]) and small geometric helpers.

use super::*;

/// An angle with its sine and cosine, so that sums and the forward check need no trigonometry. The angle is
/// not wrapped by the operations (|a| stays below 6π here); [`LegIk::finish`] wraps it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Angle {
    pub(super) a: Real,
    pub(super) s: Real,
    pub(super) c: Real,
}

impl Angle {
    pub(super) const ZERO: Angle = Angle {
        a: 0.0,
        s: 0.0,
        c: 1.0,
    };
    /// The angle of the vector `(c, s)` (any length; the zero vector gives 0).
    #[inline]
    pub(super) fn from_sc(s: Real, c: Real) -> Angle {
        Base::from_sc(s, c).angle()
    }
    #[inline]
    pub(super) fn of(a: Real) -> Angle {
        let (s, c) = sin_cos(a);
        Angle { a, s, c }
    }
    #[inline]
    pub(super) fn add(self, o: Angle) -> Angle {
        Angle {
            a: self.a + o.a,
            s: self.s * o.c + self.c * o.s,
            c: self.c * o.c - self.s * o.s,
        }
    }
    #[inline]
    pub(super) fn sub(self, o: Angle) -> Angle {
        Angle {
            a: self.a - o.a,
            s: self.s * o.c - self.c * o.s,
            c: self.c * o.c + self.s * o.s,
        }
    }
    #[inline]
    pub(super) fn neg(self) -> Angle {
        Angle {
            a: -self.a,
            s: -self.s,
            c: self.c,
        }
    }
    #[inline]
    pub(super) fn pi_minus(self) -> Angle {
        Angle {
            a: PI - self.a,
            s: self.s,
            c: -self.c,
        }
    }
    #[inline]
    pub(super) fn plus_pi(self) -> Angle {
        Angle {
            a: self.a + PI,
            s: -self.s,
            c: -self.c,
        }
    }
    #[inline]
    pub(super) fn rx(&self) -> Matrix3 {
        Matrix3::new(1.0, 0.0, 0.0, 0.0, self.c, -self.s, 0.0, self.s, self.c)
    }
}

/// The operations on angles that build the branches of a solution from the base angles (see
/// [`LegIk::branch_of`]).
pub(super) trait AngleOps: Copy {
    fn add(self, o: Self) -> Self;
    fn sub(self, o: Self) -> Self;
    fn neg(self) -> Self;
    fn pi_minus(self) -> Self;
    fn plus_pi(self) -> Self;
}

impl AngleOps for Angle {
    #[inline]
    fn add(self, o: Self) -> Self {
        Angle::add(self, o)
    }
    #[inline]
    fn sub(self, o: Self) -> Self {
        Angle::sub(self, o)
    }
    #[inline]
    fn neg(self) -> Self {
        Angle::neg(self)
    }
    #[inline]
    fn pi_minus(self) -> Self {
        Angle::pi_minus(self)
    }
    #[inline]
    fn plus_pi(self) -> Self {
        Angle::plus_pi(self)
    }
}

/// An angle known only by its sine and cosine: [`Angle`] without the arc tangent, through the same
/// formulas (so the sines and cosines of the two agree bit for bit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Trig {
    pub(super) s: Real,
    pub(super) c: Real,
}

impl AngleOps for Trig {
    #[inline]
    fn add(self, o: Self) -> Self {
        Trig {
            s: self.s * o.c + self.c * o.s,
            c: self.c * o.c - self.s * o.s,
        }
    }
    #[inline]
    fn sub(self, o: Self) -> Self {
        Trig {
            s: self.s * o.c - self.c * o.s,
            c: self.c * o.c + self.s * o.s,
        }
    }
    #[inline]
    fn neg(self) -> Self {
        Trig {
            s: -self.s,
            c: self.c,
        }
    }
    #[inline]
    fn pi_minus(self) -> Self {
        Trig {
            s: self.s,
            c: -self.c,
        }
    }
    #[inline]
    fn plus_pi(self) -> Self {
        Trig {
            s: -self.s,
            c: -self.c,
        }
    }
}

/// A base angle of a solution as the direction it was read from: `raw = (y, x)` (any length; the arc tangent
/// `atan2(y, x)` is deferred) and its normalised sine and cosine.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Base {
    pub(super) raw: [Real; 2],
    pub(super) trig: Trig,
}

impl Base {
    /// The direction `(c, s)`; the zero vector gives the angle 0.
    #[inline]
    pub(super) fn from_sc(s: Real, c: Real) -> Base {
        let n = sqrt(s * s + c * c);
        if n > 0.0 {
            let inv = 1.0 / n;
            Base {
                raw: [s, c],
                trig: Trig {
                    s: s * inv,
                    c: c * inv,
                },
            }
        } else {
            Base {
                raw: [0.0, 1.0],
                trig: Trig { s: 0.0, c: 1.0 },
            }
        }
    }
    /// The [`Angle`]: `Angle::from_sc(raw)`.
    #[inline]
    pub(super) fn angle(self) -> Angle {
        Angle {
            a: atan2(self.raw[0], self.raw[1]),
            s: self.trig.s,
            c: self.trig.c,
        }
    }
}

/// The six base angles `[g2, g6, σ, β, γ, g4]` of a full-pose solve (see [`LegIk::full_pose_bases`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Bases(pub(super) [Base; 6]);

impl Bases {
    #[inline]
    pub(super) fn angles(&self) -> [Angle; 6] {
        self.0.map(Base::angle)
    }
}

/// The angle θ with chord `2 sin(θ/2) = chord`; the series below 1e-4 (relative error < 1e-9).
#[inline]
pub(super) fn angle_from_chord(chord: Real) -> Real {
    if chord < 1e-4 {
        chord
    } else {
        2.0 * asin((0.5 * chord).min(1.0))
    }
}

/// A rotation whose third column is the unit vector `z`.
pub(super) fn rotation_with_z(z: &Vector3) -> Matrix3 {
    let helper = if abs(z.x) < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let y = z.cross(&helper).normalize();
    let x = y.cross(z);
    Matrix3::from_columns(&[x, y, *z])
}
