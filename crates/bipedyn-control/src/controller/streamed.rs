//! The streaming gait planner ([`StreamingPlanner`], `gait::stream` of the core) as a reference source.

use alloc::format;

use bipedyn_core::gait::stream::{StreamError, StreamingPlanner};
use bipedyn_core::gait::GaitSample;
use bipedyn_core::math::Real;

use super::reference::interpolate;
use super::{Fault, ReferenceSource};
use crate::error::{Error, Result};

/// The most samples [`StreamedWalk::reference`] pulls from the planner in one call: the walk time of one tick
/// may run this many stream samples ahead of the previous one (a controller ticking slower than the stream's
/// rate by more than this is a [`Fault::Reference`]). Bounds the work per tick.
pub const MAX_PULLS_PER_TICK: usize = 8;

/// A walk planned while walking, by the core's [`StreamingPlanner`], as the controller's reference: the
/// planner's samples are pulled as the walk time passes them (at most [`MAX_PULLS_PER_TICK`] per tick, each
/// a bounded amount of the planner's work, nothing allocated) and interpolated between the last two pulled
/// as [`PlannedWalk`](super::PlannedWalk) does (cubic Hermite; exact at the samples).
///
/// Steps are pushed and the walk's end requested on the planner ([`StreamedWalk::planner_mut`], e.g. through
/// [`WalkingController::source_mut`](super::WalkingController::source_mut)): a stream has no end of its own
/// (its [`duration`](ReferenceSource::duration) is infinite; after its closing step it stands still), and it
/// cannot be rewound. The controller's own [`request_stop`](super::WalkingController::request_stop) slows the
/// walk time to rest in the next double-support phase over the full
/// [`stop_ramp`](super::ControllerOptions::stop_ramp) (the stream does not say how long that phase lasts);
/// the planner's `stop` ends the walk with its closing step instead.
pub struct StreamedWalk {
    planner: StreamingPlanner,
    /// The last two samples pulled (`a.time < b.time`).
    a: GaitSample,
    b: GaitSample,
    fault: Option<StreamError>,
}

impl StreamedWalk {
    /// The reference of `planner` (steps may be queued already): pulls its first two samples.
    /// [`Error::InvalidWalk`] if the planner fails on them.
    pub fn new(mut planner: StreamingPlanner) -> Result<Self> {
        let bad = |e: StreamError| Error::InvalidWalk {
            reason: format!("the streaming planner failed at its start: {e}"),
        };
        let a = planner.next().map_err(bad)?;
        let b = planner.next().map_err(bad)?;
        Ok(Self {
            planner,
            a,
            b,
            fault: None,
        })
    }

    /// The planner.
    pub fn planner(&self) -> &StreamingPlanner {
        &self.planner
    }

    /// The planner, to push steps or request the end of the walk.
    pub fn planner_mut(&mut self) -> &mut StreamingPlanner {
        &mut self.planner
    }

    /// Why the last reference failed, if the planner did ([`Fault::Reference`] in the controller).
    pub fn stream_fault(&self) -> Option<StreamError> {
        self.fault
    }
}

impl ReferenceSource for StreamedWalk {
    fn reference(&mut self, s: Real) -> core::result::Result<GaitSample, Fault> {
        let mut pulls = 0;
        while self.b.time < s {
            if pulls == MAX_PULLS_PER_TICK {
                return Err(Fault::Reference);
            }
            match self.planner.next() {
                Ok(n) => {
                    self.a = self.b;
                    self.b = n;
                }
                Err(e) => {
                    self.fault = Some(e);
                    return Err(Fault::Reference);
                }
            }
            pulls += 1;
        }
        if s <= self.a.time || !s.is_finite() {
            return Ok(self.a);
        }
        if s >= self.b.time {
            return Ok(self.b);
        }
        Ok(interpolate(&self.a, &self.b, s))
    }

    fn phase_end(&self, _s: Real) -> Real {
        Real::INFINITY
    }

    fn duration(&self) -> Real {
        Real::INFINITY
    }

    fn rewind(&mut self) -> bool {
        false
    }
}
