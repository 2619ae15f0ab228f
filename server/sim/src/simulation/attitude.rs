//! Attitude figures tracked during the aerobatic phases: the generalized
//! flipping angle of the current sub-rotation (2.73)–(2.74) and the ideal
//! frame I driven by ω_d (2.65) with the attitude error Θ against it (2.70).

use crate::maneuver::{
    ManeuverPlan, ManeuverTimes, Reference, axis_alignment, flipping_angle, unwrap_angle,
};
use crate::math::Quat;

/// The flipping angle, unwrapped, from the start of the current segment.
#[derive(Debug, Clone, Copy)]
pub(super) struct FlipAngle {
    q_seg_start: Quat,
    q_u: Quat,
    seg: usize,
    /// rad, 0 outside the aerobatic phases.
    pub(super) angle: f64,
}

impl FlipAngle {
    pub(super) fn new() -> FlipAngle {
        FlipAngle {
            q_seg_start: Quat::IDENTITY,
            q_u: axis_alignment([1.0, 0.0, 0.0]),
            seg: usize::MAX,
            angle: 0.0,
        }
    }

    /// A maneuver starts: its first segment starts a new angle.
    pub(super) fn restart(&mut self) {
        self.seg = usize::MAX;
    }

    /// Starts the angle again at attitude `q` when the reference enters a
    /// new segment (aerobatic phases only).
    pub(super) fn follow_segment(&mut self, reference: &Reference, q: Quat) {
        if reference.segment != self.seg {
            self.seg = reference.segment;
            self.q_seg_start = q;
            self.q_u = axis_alignment(reference.axis);
            self.angle = 0.0;
        }
    }

    /// The angle at attitude `q` (2.73)–(2.74), or 0 outside the aerobatic
    /// phases.
    pub(super) fn update(&mut self, aerobatic: bool, q: Quat) {
        self.angle = if aerobatic {
            unwrap_angle(
                self.angle,
                flipping_angle(self.q_seg_start.conj().hamilton(q), self.q_u),
            )
        } else {
            0.0
        };
    }
}

/// The ideal frame I (2.65) and the attitude error Θ (2.70) against it.
#[derive(Debug, Clone, Copy)]
pub(super) struct IdealFrame {
    pub(super) q_ideal: Quat,
    /// Θ, rad, 0 outside the aerobatic phases.
    pub(super) theta: f64,
}

impl IdealFrame {
    pub(super) fn new() -> IdealFrame {
        IdealFrame {
            q_ideal: Quat::IDENTITY,
            theta: 0.0,
        }
    }

    /// Θ (2.70) against I at attitude `q` on a control tick at `t`; then I
    /// advanced to the next tick (period `tc`) with ω_d at the interval's
    /// midpoint (q̇_d = ½ q_d ⊗ [0, ω_d]).
    pub(super) fn update(
        &mut self,
        aerobatic: bool,
        q: Quat,
        plan: &ManeuverPlan,
        mt: &ManeuverTimes,
        t: f64,
        tc: f64,
    ) {
        self.theta = if aerobatic {
            self.q_ideal.conj().hamilton(q).angle()
        } else {
            0.0
        };
        if aerobatic {
            let t_mid = t + 0.5 * tc;
            let w_mid = if t_mid < mt.maneuver_end {
                plan.omega_d(t_mid - mt.maneuver_start)
            } else {
                [0.0; 3]
            };
            self.q_ideal = self.q_ideal.integrate_body_rate(w_mid, tc);
        }
    }
}
