//! Flight plans for the flapping-wing robots: take-off, hover at a point,
//! altitude and position steps, landing (the seed's Chapter 6.3
//! experiments), and a flip attempt (its future work). A plan compiles into
//! a timeline of pieces; each control tick asks it for the command.
//!
//! Moves follow the quintic s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (zero velocity and
//! acceleration at both ends), so r_d, ṙ_d and r̈_d of (6.9) are exact; a
//! ramp of 0 s is a true step (r_d jumps, ṙ_d = r̈_d = 0). A flip follows
//! (6.6) with the speed profile (2.6)–(2.9) about a body-fixed axis, whose
//! solution is q_d(t) = q_d(0) ⊗ exp(½ θ(t) a_f) with θ the profile's angle.

use serde::{Deserialize, Serialize};

use super::control::Command;
use crate::error::{FieldError, FieldResult};
use crate::maneuver::{SpeedProfile, SubRotation};
use crate::math::{Quat, Vec3, scale};
use crate::settings::{Described, Setting, validate};

/// Most segments in one plan.
pub const MAX_PLAN_SEGMENTS: usize = 64;
/// The landing reference ends this far below the ground, m, so that the
/// robot settles onto it.
pub const LANDING_UNDERSHOOT_M: f64 = 0.01;
/// Lowest altitude a step may command, m.
pub const MIN_STEP_ALTITUDE_M: f64 = 0.01;

/// Rise from the ground (or the current point) to an altitude.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Takeoff {
    pub altitude_m: f64,
    pub duration_s: f64,
}

/// Hold the current point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Hover {
    pub duration_s: f64,
}

/// Change the altitude by `delta_m` over `ramp_s`, then hold for `hold_s`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct AltitudeStep {
    pub delta_m: f64,
    #[serde(default)]
    pub ramp_s: f64,
    pub hold_s: f64,
}

/// Move in the n1–n2 plane by `delta_m` over `ramp_s`, then hold for `hold_s`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct PositionStep {
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 2], min_items = 2, max_items = 2))]
    pub delta_m: [f64; 2],
    #[serde(default)]
    pub ramp_s: f64,
    pub hold_s: f64,
}

/// Descend to the ground over `duration_s`; the wings stop at touchdown.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Land {
    pub duration_s: f64,
    /// Time after the descent for the robot to settle, s.
    #[serde(default = "d_idle")]
    pub idle_s: f64,
}

fn d_idle() -> f64 {
    0.5
}

/// A flip attempt: climb with a set thrust (level attitude), rotate by the
/// speed profile with a set thrust, then recover to the point held before.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Flip {
    pub rotation: SubRotation,
    pub climb_s: f64,
    pub climb_thrust_fraction: f64,
    pub flip_thrust_fraction: f64,
    pub recover_s: f64,
}

/// One segment of a plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PlanSegment {
    Takeoff(Takeoff),
    Hover(Hover),
    AltitudeStep(AltitudeStep),
    PositionStep(PositionStep),
    Land(Land),
    Flip(Flip),
}

/// A flight plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct FlapperPlan {
    /// Where the robot starts (n3 = 0: on the ground), m.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub start_m: Vec3,
    /// The plan's yaw ψ_d (used by the `hold` yaw mode and flips), rad.
    #[serde(default)]
    pub yaw_rad: f64,
    pub segments: Vec<PlanSegment>,
}

const DURATION: Setting = Setting::real("duration_s", "duration", "s", 0.0, 600.0);

impl Described for Takeoff {
    const SETTINGS: &'static [Setting] = &[
        Setting::real("altitude_m", "altitude", "m", MIN_STEP_ALTITUDE_M, 10.0),
        Setting::real("duration_s", "duration", "s", 0.05, 600.0),
    ];
}
impl Described for Hover {
    const SETTINGS: &'static [Setting] = &[DURATION];
}
impl Described for AltitudeStep {
    const SETTINGS: &'static [Setting] = &[
        Setting::real("delta_m", "altitude change", "m", -10.0, 10.0),
        Setting::real("ramp_s", "ramp", "s", 0.0, 600.0).doc("0: a true step"),
        Setting::real("hold_s", "hold", "s", 0.0, 600.0),
    ];
}
impl Described for PositionStep {
    const SETTINGS: &'static [Setting] = &[
        Setting::array("delta_m", "move in n1, n2", "m", &[2], -10.0, 10.0),
        Setting::real("ramp_s", "ramp", "s", 0.0, 600.0).doc("0: a true step"),
        Setting::real("hold_s", "hold", "s", 0.0, 600.0),
    ];
}
impl Described for Land {
    const SETTINGS: &'static [Setting] = &[
        Setting::real("duration_s", "descent", "s", 0.05, 600.0),
        Setting::real("idle_s", "settle", "s", 0.0, 60.0),
    ];
}
impl Described for Flip {
    const SETTINGS: &'static [Setting] = &[
        Setting::real("climb_s", "climb", "s", 0.0, 10.0),
        Setting::real("climb_thrust_fraction", "climb thrust / max", "", 0.0, 1.0),
        Setting::real("flip_thrust_fraction", "flip thrust / max", "", 0.0, 1.0),
        Setting::real("recover_s", "recover", "s", 0.0, 600.0),
    ];
    fn check_relations(&self) -> FieldResult<()> {
        self.rotation
            .plan_segment()
            .map(|_| ())
            .map_err(|e| e.within("rotation"))
    }
}

/// Flight-phase codes of the telemetry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum FlapperPhase {
    Takeoff,
    Hover,
    AltitudeStep,
    PositionStep,
    Land,
    Climb,
    Flip,
    Recover,
    Landed,
}

impl FlapperPhase {
    pub const ALL: [FlapperPhase; 9] = [
        FlapperPhase::Takeoff,
        FlapperPhase::Hover,
        FlapperPhase::AltitudeStep,
        FlapperPhase::PositionStep,
        FlapperPhase::Land,
        FlapperPhase::Climb,
        FlapperPhase::Flip,
        FlapperPhase::Recover,
        FlapperPhase::Landed,
    ];

    pub fn code(self) -> u8 {
        Self::ALL.iter().position(|p| *p == self).unwrap_or(0) as u8
    }

    pub fn label(self) -> &'static str {
        match self {
            FlapperPhase::Takeoff => "take-off",
            FlapperPhase::Hover => "hover",
            FlapperPhase::AltitudeStep => "altitude step",
            FlapperPhase::PositionStep => "position step",
            FlapperPhase::Land => "landing",
            FlapperPhase::Climb => "climb",
            FlapperPhase::Flip => "flip",
            FlapperPhase::Recover => "recover",
            FlapperPhase::Landed => "landed",
        }
    }

    /// Phases in which the robot holds a point (the error metrics' window).
    pub fn is_hold(self) -> bool {
        matches!(
            self,
            FlapperPhase::Hover | FlapperPhase::AltitudeStep | FlapperPhase::PositionStep
        )
    }
}

/// What one piece of the timeline asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
enum PieceKind {
    /// Quintic from `from` to `to` over `ramp_s`, then hold `to`.
    Move { from: Vec3, to: Vec3, ramp_s: f64 },
    /// Level attitude at a set thrust fraction (the flip's climb).
    Climb { thrust_fraction: f64 },
    /// The flip's rotation at a set thrust fraction.
    Rotate {
        axis: Vec3,
        profile: SpeedProfile,
        thrust_fraction: f64,
    },
}

/// One piece of the timeline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    pub start_s: f64,
    pub end_s: f64,
    pub phase: FlapperPhase,
    /// Index of the plan segment it comes from.
    pub segment: usize,
    kind: PieceKind,
}

/// A compiled plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Timeline {
    pub pieces: Vec<Piece>,
    pub duration_s: f64,
    pub yaw_rad: f64,
    /// Highest reference altitude, m.
    pub max_altitude_m: f64,
}

/// The reference at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanRef {
    pub piece: usize,
    pub phase: FlapperPhase,
    /// r_d, m (for the attitude pieces: the point held before them).
    pub pos_m: Vec3,
    pub vel_m_s: Vec3,
    pub acc_m_s2: Vec3,
}

fn quintic(tau: f64) -> (f64, f64, f64) {
    let t = tau.clamp(0.0, 1.0);
    let t2 = t * t;
    let t3 = t2 * t;
    (
        10.0 * t3 - 15.0 * t2 * t2 + 6.0 * t3 * t2,
        30.0 * t2 - 60.0 * t3 + 30.0 * t2 * t2,
        60.0 * t - 180.0 * t2 + 120.0 * t3,
    )
}

impl FlapperPlan {
    /// Validates every segment and compiles the timeline; errors name the
    /// field, e.g. `segments[2].delta_m`.
    pub fn compile(&self) -> FieldResult<Timeline> {
        for (i, x) in self.start_m.iter().enumerate() {
            if !x.is_finite() || x.abs() > 100.0 || (i == 2 && *x < 0.0) {
                return Err(FieldError::new(
                    format!("start_m[{i}]"),
                    x,
                    if i == 2 {
                        "0 to 100 m"
                    } else {
                        "-100 to 100 m"
                    },
                ));
            }
        }
        if !self.yaw_rad.is_finite() || self.yaw_rad.abs() > 2.0 * std::f64::consts::PI {
            return Err(FieldError::new("yaw_rad", self.yaw_rad, "-2π to 2π rad"));
        }
        let n = self.segments.len();
        if n == 0 || n > MAX_PLAN_SEGMENTS {
            return Err(FieldError::new(
                "segments",
                format!("{n} segments"),
                format!("1 to {MAX_PLAN_SEGMENTS} segments"),
            ));
        }
        let mut pieces = Vec::new();
        let mut t = 0.0;
        let mut at = self.start_m;
        let mut max_alt = at[2];
        for (i, seg) in self.segments.iter().enumerate() {
            let field = |e: FieldError| e.within(&format!("segments[{i}]"));
            let mut push = |dur: f64, phase, kind, t: &mut f64| {
                pieces.push(Piece {
                    start_s: *t,
                    end_s: *t + dur,
                    phase,
                    segment: i,
                    kind,
                });
                *t += dur;
            };
            let airborne = at[2] > 0.0;
            match seg {
                PlanSegment::Takeoff(s) => {
                    validate(s).map_err(field)?;
                    let to = [at[0], at[1], s.altitude_m];
                    push(
                        s.duration_s,
                        FlapperPhase::Takeoff,
                        PieceKind::Move {
                            from: at,
                            to,
                            ramp_s: s.duration_s,
                        },
                        &mut t,
                    );
                    at = to;
                }
                PlanSegment::Hover(s) => {
                    validate(s).map_err(field)?;
                    push(
                        s.duration_s,
                        FlapperPhase::Hover,
                        PieceKind::Move {
                            from: at,
                            to: at,
                            ramp_s: 0.0,
                        },
                        &mut t,
                    );
                }
                PlanSegment::AltitudeStep(s) => {
                    validate(s).map_err(field)?;
                    let to = [at[0], at[1], at[2] + s.delta_m];
                    if to[2] < MIN_STEP_ALTITUDE_M {
                        return Err(field(FieldError::new(
                            "delta_m",
                            s.delta_m,
                            format!(
                                "at least {} m from the altitude {} m (the step must end {MIN_STEP_ALTITUDE_M} m or more above the ground; land with a land segment)",
                                MIN_STEP_ALTITUDE_M - at[2],
                                at[2]
                            ),
                        )));
                    }
                    push(
                        s.ramp_s + s.hold_s,
                        FlapperPhase::AltitudeStep,
                        PieceKind::Move {
                            from: at,
                            to,
                            ramp_s: s.ramp_s,
                        },
                        &mut t,
                    );
                    at = to;
                }
                PlanSegment::PositionStep(s) => {
                    validate(s).map_err(field)?;
                    if !airborne {
                        return Err(field(FieldError::new(
                            "kind",
                            "position_step",
                            "a take-off (or a start above the ground) before a position step",
                        )));
                    }
                    let to = [at[0] + s.delta_m[0], at[1] + s.delta_m[1], at[2]];
                    push(
                        s.ramp_s + s.hold_s,
                        FlapperPhase::PositionStep,
                        PieceKind::Move {
                            from: at,
                            to,
                            ramp_s: s.ramp_s,
                        },
                        &mut t,
                    );
                    at = to;
                }
                PlanSegment::Land(s) => {
                    validate(s).map_err(field)?;
                    if i + 1 != n {
                        return Err(field(FieldError::new(
                            "kind",
                            "land",
                            "the last segment (nothing flies after a landing)",
                        )));
                    }
                    let to = [at[0], at[1], -LANDING_UNDERSHOOT_M];
                    push(
                        s.duration_s + s.idle_s,
                        FlapperPhase::Land,
                        PieceKind::Move {
                            from: at,
                            to,
                            ramp_s: s.duration_s,
                        },
                        &mut t,
                    );
                    at = [at[0], at[1], 0.0];
                }
                PlanSegment::Flip(s) => {
                    validate(s).map_err(field)?;
                    if !airborne {
                        return Err(field(FieldError::new(
                            "kind",
                            "flip",
                            "a take-off (or a start above the ground) before a flip",
                        )));
                    }
                    let (axis, profile) = s
                        .rotation
                        .plan_segment()
                        .map_err(|e| field(e.within("rotation")))?;
                    push(
                        s.climb_s,
                        FlapperPhase::Climb,
                        PieceKind::Climb {
                            thrust_fraction: s.climb_thrust_fraction,
                        },
                        &mut t,
                    );
                    push(
                        profile.duration(),
                        FlapperPhase::Flip,
                        PieceKind::Rotate {
                            axis,
                            profile,
                            thrust_fraction: s.flip_thrust_fraction,
                        },
                        &mut t,
                    );
                    push(
                        s.recover_s,
                        FlapperPhase::Recover,
                        PieceKind::Move {
                            from: at,
                            to: at,
                            ramp_s: 0.0,
                        },
                        &mut t,
                    );
                }
            }
            max_alt = max_alt.max(at[2]);
        }
        Ok(Timeline {
            pieces,
            duration_s: t,
            yaw_rad: self.yaw_rad,
            max_altitude_m: max_alt,
        })
    }
}

impl Timeline {
    /// Index of the piece active at `t_s` (the last one after the end).
    pub fn piece_at(&self, t_s: f64) -> usize {
        self.pieces
            .iter()
            .position(|p| t_s < p.end_s)
            .unwrap_or(self.pieces.len() - 1)
    }

    /// The point reference at `t_s` (for attitude pieces, the point held
    /// before them, with zero derivatives).
    pub fn reference(&self, t_s: f64) -> PlanRef {
        let i = self.piece_at(t_s);
        let p = &self.pieces[i];
        let (pos, vel, acc) = match p.kind {
            PieceKind::Move { from, to, ramp_s } => {
                if ramp_s <= 0.0 {
                    (to, [0.0; 3], [0.0; 3])
                } else {
                    let (s, ds, dds) = quintic((t_s - p.start_s) / ramp_s);
                    let mut r = [0.0; 3];
                    let mut v = [0.0; 3];
                    let mut a = [0.0; 3];
                    for k in 0..3 {
                        let d = to[k] - from[k];
                        r[k] = from[k] + d * s;
                        v[k] = d * ds / ramp_s;
                        a[k] = d * dds / (ramp_s * ramp_s);
                    }
                    (r, v, a)
                }
            }
            PieceKind::Climb { .. } | PieceKind::Rotate { .. } => {
                (self.hold_before(i), [0.0; 3], [0.0; 3])
            }
        };
        PlanRef {
            piece: i,
            phase: p.phase,
            pos_m: pos,
            vel_m_s: vel,
            acc_m_s2: acc,
        }
    }

    /// The point held by the last move before piece `i`.
    fn hold_before(&self, i: usize) -> Vec3 {
        self.pieces[..i]
            .iter()
            .rev()
            .find_map(|p| match p.kind {
                PieceKind::Move { to, .. } => Some(to),
                _ => None,
            })
            .unwrap_or([0.0; 3])
    }

    /// The controller command at `t_s`; `max_thrust_n` scales the thrust
    /// fractions, `flip_start` is the level attitude the climb holds and the
    /// rotation starts from (the run loop records it with the measured yaw).
    pub fn command(&self, t_s: f64, max_thrust_n: f64, flip_start: Quat) -> Command {
        self.command_at(&self.reference(t_s), t_s, max_thrust_n, flip_start)
    }

    /// [`Timeline::command`] with the reference at `t_s` already computed.
    pub fn command_at(
        &self,
        r: &PlanRef,
        t_s: f64,
        max_thrust_n: f64,
        flip_start: Quat,
    ) -> Command {
        let p = &self.pieces[r.piece];
        match p.kind {
            PieceKind::Move { .. } => Command::Track {
                pos_m: r.pos_m,
                vel_m_s: r.vel_m_s,
                acc_m_s2: r.acc_m_s2,
                yaw_rad: self.yaw_rad,
            },
            PieceKind::Climb { thrust_fraction } => Command::Attitude {
                q_d: flip_start,
                omega_d: [0.0; 3],
                omega_d_dot: [0.0; 3],
                thrust_n: thrust_fraction * max_thrust_n,
            },
            PieceKind::Rotate {
                axis,
                profile,
                thrust_fraction,
            } => {
                let s = profile.sample(t_s - p.start_s);
                Command::Attitude {
                    q_d: flip_start.hamilton(Quat::from_axis_angle(axis, s.angle)),
                    omega_d: scale(axis, s.w),
                    omega_d_dot: scale(axis, s.w_dot),
                    thrust_n: thrust_fraction * max_thrust_n,
                }
            }
        }
    }

    /// The rotation pieces: (start, axis, total angle, peak ω̇_d, ω_max,
    /// thrust fraction, duration of the first section).
    pub fn rotations(&self) -> Vec<RotationInfo> {
        self.pieces
            .iter()
            .filter_map(|p| match p.kind {
                PieceKind::Rotate {
                    axis,
                    profile,
                    thrust_fraction,
                } => Some(RotationInfo {
                    start_s: p.start_s,
                    segment: p.segment,
                    axis,
                    total_angle_rad: profile.theta_g.iter().sum(),
                    peak_acceleration_rad_s2: profile.peak_acceleration()[0]
                        .max(profile.peak_acceleration()[1]),
                    omega_max_rad_s: profile.omega_max,
                    thrust_fraction,
                    duration_s: profile.duration(),
                    ramp_s: profile.tau[0].min(profile.tau[2]),
                }),
                _ => None,
            })
            .collect()
    }

    /// The climbs before rotations: (duration, thrust fraction).
    pub fn climbs(&self) -> Vec<(f64, f64)> {
        self.pieces
            .iter()
            .filter_map(|p| match p.kind {
                PieceKind::Climb { thrust_fraction } => {
                    Some((p.end_s - p.start_s, thrust_fraction))
                }
                _ => None,
            })
            .collect()
    }
}

/// One rotation of a plan, for the feasibility check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotationInfo {
    pub start_s: f64,
    pub segment: usize,
    pub axis: Vec3,
    pub total_angle_rad: f64,
    pub peak_acceleration_rad_s2: f64,
    pub omega_max_rad_s: f64,
    pub thrust_fraction: f64,
    pub duration_s: f64,
    /// The shorter of the acceleration and deceleration sections, s.
    pub ramp_s: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(segments: Vec<PlanSegment>) -> FlapperPlan {
        FlapperPlan {
            start_m: [0.0; 3],
            yaw_rad: 0.0,
            segments,
        }
    }

    #[test]
    fn takeoff_hover_step_land_reference() {
        let p = plan(vec![
            PlanSegment::Takeoff(Takeoff {
                altitude_m: 0.1,
                duration_s: 1.0,
            }),
            PlanSegment::Hover(Hover { duration_s: 1.0 }),
            PlanSegment::PositionStep(PositionStep {
                delta_m: [0.05, 0.0],
                ramp_s: 0.5,
                hold_s: 1.0,
            }),
            PlanSegment::Land(Land {
                duration_s: 1.0,
                idle_s: 0.5,
            }),
        ])
        .compile()
        .unwrap();
        assert_eq!(p.duration_s, 5.0);
        let mid = p.reference(0.5);
        assert!((mid.pos_m[2] - 0.05).abs() < 1e-12, "quintic midpoint");
        // Peak climb rate of the quintic: 1.875 Δ / T.
        assert!((mid.vel_m_s[2] - 1.875 * 0.1).abs() < 1e-12);
        assert_eq!(p.reference(1.5).pos_m, [0.0, 0.0, 0.1]);
        assert_eq!(p.reference(1.5).phase, FlapperPhase::Hover);
        let held = p.reference(3.0);
        assert!((held.pos_m[0] - 0.05).abs() < 1e-12);
        let end = p.reference(4.9);
        assert!((end.pos_m[2] + LANDING_UNDERSHOOT_M).abs() < 1e-12);
        // The quintic's velocity is the derivative of its position.
        let h = 1e-6;
        let d = (p.reference(0.3 + h).pos_m[2] - p.reference(0.3 - h).pos_m[2]) / (2.0 * h);
        assert!((d - p.reference(0.3).vel_m_s[2]).abs() < 1e-6);
    }

    #[test]
    fn bad_plans_are_refused_naming_the_field() {
        let e = plan(vec![PlanSegment::PositionStep(PositionStep {
            delta_m: [0.1, 0.0],
            ramp_s: 0.0,
            hold_s: 1.0,
        })])
        .compile()
        .unwrap_err();
        assert_eq!(e.field, "segments[0].kind");
        let e = plan(vec![
            PlanSegment::Takeoff(Takeoff {
                altitude_m: 0.1,
                duration_s: 1.0,
            }),
            PlanSegment::AltitudeStep(AltitudeStep {
                delta_m: -0.2,
                ramp_s: 0.0,
                hold_s: 1.0,
            }),
        ])
        .compile()
        .unwrap_err();
        assert_eq!(e.field, "segments[1].delta_m");
        let e = plan(vec![
            PlanSegment::Land(Land {
                duration_s: 1.0,
                idle_s: 0.0,
            }),
            PlanSegment::Hover(Hover { duration_s: 1.0 }),
        ])
        .compile()
        .unwrap_err();
        assert_eq!(e.field, "segments[0].kind");
        let e = plan(vec![PlanSegment::Takeoff(Takeoff {
            altitude_m: 0.1,
            duration_s: -1.0,
        })])
        .compile()
        .unwrap_err();
        assert_eq!(e.field, "segments[0].duration_s");
        assert!(plan(vec![]).compile().is_err());
    }

    #[test]
    fn flip_follows_the_profile_about_its_axis() {
        let mut p = plan(vec![
            PlanSegment::Takeoff(Takeoff {
                altitude_m: 0.2,
                duration_s: 1.0,
            }),
            PlanSegment::Flip(Flip {
                rotation: SubRotation::default(),
                climb_s: 0.2,
                climb_thrust_fraction: 1.0,
                flip_thrust_fraction: 0.3,
                recover_s: 1.0,
            }),
        ]);
        let t = p.compile().unwrap();
        let rot = t.rotations();
        assert_eq!(rot.len(), 1);
        let r = rot[0];
        assert!((r.total_angle_rad - 2.0 * std::f64::consts::PI).abs() < 1e-12);
        let end = t.command(r.start_s + r.duration_s - 1e-9, 1e-3, Quat::IDENTITY);
        let Command::Attitude { q_d, .. } = end else {
            panic!("attitude command during the flip");
        };
        // A whole turn: back to the start attitude (up to sign).
        assert!(q_d.0[0].abs() > 1.0 - 1e-9, "{q_d:?}");
        let Command::Track { pos_m, .. } =
            t.command(r.start_s + r.duration_s + 0.5, 1e-3, Quat::IDENTITY)
        else {
            panic!("track while recovering");
        };
        assert_eq!(pos_m, [0.0, 0.0, 0.2]);
        // A bad rotation names its field inside the segment.
        if let PlanSegment::Flip(f) = &mut p.segments[1] {
            f.rotation.omega_max_rad_s = 0.0;
        }
        let e = p.compile().unwrap_err();
        assert_eq!(e.field, "segments[1].rotation.omega_max_rad_s", "{e}");
    }
}
