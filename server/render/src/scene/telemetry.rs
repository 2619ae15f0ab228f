//! Reading the run: the columns the renderer needs checked, the time range,
//! and the vehicle's state interpolated at a time.

use aerobat_sim::Run;

use crate::error::{RenderError, RenderResult};
use crate::math::{Quat, V3, v3};

/// Linearly interpolated state at a time.
#[derive(Debug, Clone, Copy)]
pub(super) struct Pose {
    pub pos: V3,
    pub q: Quat,
    pub rotor_thrust_n: [f64; 4],
    pub rotor_saturated: [bool; 4],
}

impl Pose {
    /// The state at `t`, linearly interpolated between the samples around it
    /// (attitude by nlerp; saturation of the nearer sample).
    pub fn at(run: &Run, t: f64) -> Pose {
        let tel = &run.telemetry;
        let ts = &tel.t_s;
        let n = ts.len();
        // Bracketing samples a <= b (equal for a single-sample run).
        let b = ts
            .partition_point(|&x| x <= t)
            .clamp(1, n.max(2) - 1)
            .min(n - 1);
        let a = b.saturating_sub(1).min(b);
        let (a, b) = if n == 1 { (0, 0) } else { (a, b) };
        let s = if b > a && ts[b] > ts[a] {
            ((t - ts[a]) / (ts[b] - ts[a])).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let p = |k: usize| {
            v3(
                tel.pos_world_m[0][k],
                tel.pos_world_m[1][k],
                tel.pos_world_m[2][k],
            )
        };
        let q = |k: usize| {
            Quat::from_scalar_first([
                tel.q_world_from_body[0][k],
                tel.q_world_from_body[1][k],
                tel.q_world_from_body[2][k],
                tel.q_world_from_body[3][k],
            ])
        };
        let nearest = if s < 0.5 { a } else { b };
        let (pa, pb) = (p(a), p(b));
        let pos = match (pa.is_finite(), pb.is_finite()) {
            (true, true) => pa.lerp(pb, s),
            (true, false) => pa,
            _ => pb,
        };
        let mut thrust = [0.0; 4];
        let mut sat = [false; 4];
        for i in 0..4 {
            let (ta, tb) = (tel.rotor_thrust_n[i][a], tel.rotor_thrust_n[i][b]);
            thrust[i] = if ta.is_finite() && tb.is_finite() {
                ta + (tb - ta) * s
            } else {
                0.0
            };
            sat[i] = tel.rotor_saturated[i][nearest] != 0;
        }
        Pose {
            pos,
            q: q(a).nlerp(q(b), s),
            rotor_thrust_n: thrust,
            rotor_saturated: sat,
        }
    }
}

fn check_len(name: &str, len: usize, n: usize) -> RenderResult<()> {
    if len == n {
        Ok(())
    } else {
        Err(RenderError::BadRun(format!(
            "telemetry column {name} has {len} samples, t_s has {n}"
        )))
    }
}

/// Checks that the columns the renderer reads all have `t_s.len()` samples.
pub(crate) fn validate_run(run: &Run) -> RenderResult<()> {
    let tel = &run.telemetry;
    let n = tel.t_s.len();
    if n == 0 {
        return Err(RenderError::BadRun("telemetry has no samples".into()));
    }
    for (i, c) in tel.pos_world_m.iter().enumerate() {
        check_len(&format!("pos_world_m[{i}]"), c.len(), n)?;
    }
    for (i, c) in tel.q_world_from_body.iter().enumerate() {
        check_len(&format!("q_world_from_body[{i}]"), c.len(), n)?;
    }
    for (i, c) in tel.rotor_thrust_n.iter().enumerate() {
        check_len(&format!("rotor_thrust_n[{i}]"), c.len(), n)?;
    }
    for (i, c) in tel.rotor_saturated.iter().enumerate() {
        check_len(&format!("rotor_saturated[{i}]"), c.len(), n)?;
    }
    check_len("e_omega_norm_rad_s", tel.e_omega_norm_rad_s.len(), n)?;
    check_len("phase", tel.phase.len(), n)?;
    if tel.t_s.iter().any(|t| !t.is_finite()) || tel.t_s.windows(2).any(|w| w[1] < w[0]) {
        return Err(RenderError::BadRun(
            "t_s must be finite and non-decreasing".into(),
        ));
    }
    let pos_ok = |k: usize| tel.pos_world_m.iter().all(|c| c[k].is_finite());
    if !(0..n).any(pos_ok) {
        return Err(RenderError::BadRun(
            "no sample has a finite position".into(),
        ));
    }
    Ok(())
}

/// Time range `[first, last]` of the run's samples, s.
pub(crate) fn time_range(run: &Run) -> (f64, f64) {
    let t = &run.telemetry.t_s;
    (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(0.0),
    )
}
