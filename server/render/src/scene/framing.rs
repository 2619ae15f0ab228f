//! Framing of one image: the bounds the camera frames, the vehicle scale,
//! the ground grid's spacing and rectangle, and the target of the follow
//! camera.

use aerobat_sim::Run;

use super::SceneSpec;
use super::numbers::{nice_scale, nice_step};
use super::telemetry::Pose;
use super::vehicle::VEHICLE_SPAN_M;
use crate::camera::{Bounds, FollowTarget};
use crate::error::{RenderError, RenderResult};
use crate::math::{V3, v3};
use crate::request::VEHICLE_SCALE_RANGE;

/// What one image frames, and the grid under it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Framing {
    /// The trajectory (within the frame window, if any), the ground (n3 = 0)
    /// without a window, and the vehicle around each pose, m.
    pub bounds: Bounds,
    /// Diagonal of the data's bounds, padded to at least 0.5 m.
    pub extent: f64,
    /// Drawn size of the vehicle over its real size.
    pub scale: f64,
    /// Grid spacing, m.
    pub step: f64,
    /// The ground rectangle (n1_min, n2_min, n1_max, n2_max) snapped to the
    /// grid spacing, m.
    pub ground_rect: (f64, f64, f64, f64),
}

impl Framing {
    /// Frames `spec` on the samples `valid` (finite positions) of `run` and
    /// the vehicles at `poses`.
    ///
    /// # Errors
    /// [`RenderError::BadField`] for a `vehicle_scale` out of range.
    pub fn new(
        run: &Run,
        spec: &SceneSpec,
        valid: &[usize],
        poses: &[Pose],
    ) -> RenderResult<Framing> {
        let tel = &run.telemetry;
        let pos_of = |k: usize| {
            v3(
                tel.pos_world_m[0][k],
                tel.pos_world_m[1][k],
                tel.pos_world_m[2][k],
            )
        };
        // Bounds of the trajectory (within the frame window, if any), the
        // poses and, without a window, the ground (n3 = 0).
        let in_window = |k: usize| {
            spec.frame_window_s
                .is_none_or(|(a, b)| (a..=b).contains(&tel.t_s[k]))
        };
        let framed = if valid.iter().any(|&k| in_window(k)) {
            spec.frame_window_s
        } else {
            None
        };
        let in_frame = |k: usize| framed.is_none_or(|(a, b)| (a..=b).contains(&tel.t_s[k]));
        let mut lo = V3::from_array([f64::INFINITY; 3]);
        let mut hi = -lo;
        for &k in valid.iter().filter(|&&k| in_frame(k)) {
            lo = lo.min(pos_of(k));
            hi = hi.max(pos_of(k));
        }
        if framed.is_none() {
            lo.z = lo.z.min(0.0);
            hi.z = hi.z.max(0.0);
        }
        let pad = 0.5 * ((hi - lo).length().max(0.5) - (hi - lo).length()).max(0.0);
        let lo = lo - v3(pad, pad, 0.0);
        let hi = hi + v3(pad, pad, pad);
        let extent = (hi - lo).length().max(0.5);

        let scale = match spec.vehicle_scale {
            Some(s) if VEHICLE_SCALE_RANGE.contains(&s) => s,
            Some(s) => {
                return Err(RenderError::bad_field(
                    "vehicle_scale",
                    s,
                    format!(
                        "{}..={}",
                        VEHICLE_SCALE_RANGE.start(),
                        VEHICLE_SCALE_RANGE.end()
                    ),
                ));
            }
            None => nice_scale(0.1 * extent / VEHICLE_SPAN_M).min(*VEHICLE_SCALE_RANGE.end()),
        };
        let vehicle_reach = 0.5 * VEHICLE_SPAN_M * scale * 1.3;
        let mut bounds = Bounds { min: lo, max: hi };
        for p in poses {
            bounds.min = bounds
                .min
                .min(p.pos - v3(vehicle_reach, vehicle_reach, vehicle_reach));
            bounds.max = bounds
                .max
                .max(p.pos + v3(vehicle_reach, vehicle_reach, vehicle_reach));
        }

        // Ground rectangle snapped to the grid spacing.
        let step = nice_step(extent / 8.0);
        let margin = (0.12 * extent).max(step);
        let gx0 = ((bounds.min.x - margin) / step).floor() * step;
        let gy0 = ((bounds.min.y - margin) / step).floor() * step;
        let gx1 = ((bounds.max.x + margin) / step).ceil() * step;
        let gy1 = ((bounds.max.y + margin) / step).ceil() * step;
        Ok(Framing {
            bounds,
            extent,
            scale,
            step,
            ground_rect: (gx0, gy0, gx1, gy1),
        })
    }
}

/// The follow camera's target: the middle pose, heading along its b1
/// projected on the ground (n1 where that projection is short), at a distance
/// of six vehicle spans.
pub(super) fn follow_target(poses: &[Pose], scale: f64) -> Option<FollowTarget> {
    poses.get(poses.len() / 2).map(|p| {
        let b1 = p.q.rotate(V3::X);
        let horiz = v3(b1.x, b1.y, 0.0);
        let heading = if horiz.length() > 0.3 {
            horiz.normalized_or(V3::X)
        } else {
            V3::X
        };
        FollowTarget {
            pos: p.pos,
            heading,
            distance: VEHICLE_SPAN_M * scale * 6.0,
        }
    })
}
