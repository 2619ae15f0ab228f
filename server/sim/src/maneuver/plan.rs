//! Maneuvers (MODEL.md §2): the three-section speed profile (2.6)–(2.9), a
//! maneuver as a sequence of sub-rotations about body-fixed axes
//! (Definition 5.1), the reference ω_d(t), ω̇_d(t), ω̈_d(t) in the body
//! frame, and the generalized flipping angle (2.73)–(2.74).

use serde::{Deserialize, Serialize};

use crate::error::{FieldError, FieldResult};
use crate::math::{Quat, Vec3, norm, scale};
use crate::settings::{Described, Setting, range_text, validate};

/// Largest rotation of one sub-rotation accepted, rad (10 turns).
pub const MAX_ANGLE_RAD: f64 = 20.0 * std::f64::consts::PI;
/// Largest plateau speed accepted, rad/s (the gyro check is separate).
pub const MAX_OMEGA_RAD_S: f64 = 200.0;
/// Most sub-rotations in one maneuver.
pub const MAX_SEGMENTS: usize = 32;
/// Smallest acceleration or deceleration angle θ_g1, θ_g3 accepted, rad
/// (exclusive): (2.6) and (2.8) divide by it.
pub const MIN_RAMP_ANGLE_RAD: f64 = 1e-3;

/// One sub-rotation as written in a preset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct SubRotation {
    /// Body-fixed rotation axis a_f (normalised on validation). Reverse the
    /// axis to rotate the other way.
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub axis: Vec3,
    /// Angle accumulated in the acceleration, plateau and deceleration
    /// sections [θ_g1, θ_g2, θ_g3], rad. θ_g1, θ_g3 > 0, θ_g2 ≥ 0.
    pub theta_g_rad: [f64; 3],
    /// Plateau speed ω_max, rad/s.
    pub omega_max_rad_s: f64,
}

/// A maneuver as written in a preset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Maneuver {
    pub name: String,
    pub segments: Vec<SubRotation>,
}

/// The speed profile of one sub-rotation, (2.6)–(2.9), with its constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedProfile {
    pub omega_max: f64,
    pub theta_g: [f64; 3],
    beta1: f64,
    alpha1: f64,
    beta3: f64,
    alpha3: f64,
    /// Section durations τ1, τ2, τ3, s.
    pub tau: [f64; 3],
}

/// Value and first two derivatives of a scalar profile at one time.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ProfileSample {
    /// ω_d, rad/s.
    pub w: f64,
    /// ω̇_d, rad/s².
    pub w_dot: f64,
    /// ω̈_d, rad/s³.
    pub w_ddot: f64,
    /// ∫ω_d from the start, rad.
    pub angle: f64,
}

impl SpeedProfile {
    /// Builds the profile; arguments must already be validated (positive).
    pub fn new(theta_g: [f64; 3], omega_max: f64) -> SpeedProfile {
        let beta1 = theta_g[0] / omega_max;
        let beta3 = theta_g[2] / omega_max;
        SpeedProfile {
            omega_max,
            theta_g,
            beta1,
            alpha1: -0.75 * omega_max / (beta1 * beta1 * beta1),
            beta3,
            alpha3: -0.75 * omega_max / (beta3 * beta3 * beta3),
            tau: [2.0 * beta1, theta_g[1] / omega_max, 2.0 * beta3],
        }
    }

    /// Total duration t_tot = τ1 + τ2 + τ3, s.
    pub fn duration(&self) -> f64 {
        self.tau[0] + self.tau[1] + self.tau[2]
    }

    /// Peak angular acceleration of the first and last sections,
    /// ω̇_max = (3/4) ω_max²/θ_g (rad/s²).
    pub fn peak_acceleration(&self) -> [f64; 2] {
        let w2 = self.omega_max * self.omega_max;
        [0.75 * w2 / self.theta_g[0], 0.75 * w2 / self.theta_g[2]]
    }

    /// ω_d alone at `t` seconds after the start, rad/s (zero outside).
    #[inline]
    pub fn speed(&self, t: f64) -> f64 {
        let [t1, t2, _] = self.tau;
        let total = self.duration();
        if t <= 0.0 || t >= total {
            0.0
        } else if t <= t1 {
            let (a, b) = (self.alpha1, self.beta1);
            let d = t - b;
            a / 3.0 * d * d * d - a * b * b * t + a / 3.0 * b * b * b
        } else if t <= t1 + t2 {
            self.omega_max
        } else {
            let (a, b) = (self.alpha3, self.beta3);
            let s = total - t;
            let d = s - b;
            a / 3.0 * d * d * d - a * b * b * s + a / 3.0 * b * b * b
        }
    }

    /// Samples the profile at `t` seconds after its start (zero outside).
    pub fn sample(&self, t: f64) -> ProfileSample {
        let [t1, t2, _] = self.tau;
        let total = self.duration();
        if t <= 0.0 {
            return ProfileSample::default();
        }
        if t >= total {
            return ProfileSample {
                angle: self.theta_g.iter().sum(),
                ..Default::default()
            };
        }
        if t <= t1 {
            // (2.6): ω = (α/3)(t−β)³ − αβ²t + (α/3)β³
            let (a, b) = (self.alpha1, self.beta1);
            let d = t - b;
            let w = a / 3.0 * d * d * d - a * b * b * t + a / 3.0 * b * b * b;
            let w_dot = a * d * d - a * b * b;
            let w_ddot = 2.0 * a * d;
            // ∫ω = (α/12)(t−β)⁴ − αβ²t²/2 + (α/3)β³ t − (α/12)β⁴
            let angle = a / 12.0 * d.powi(4) - 0.5 * a * b * b * t * t + a / 3.0 * b.powi(3) * t
                - a / 12.0 * b.powi(4);
            ProfileSample {
                w,
                w_dot,
                w_ddot,
                angle,
            }
        } else if t <= t1 + t2 {
            ProfileSample {
                w: self.omega_max,
                w_dot: 0.0,
                w_ddot: 0.0,
                angle: self.theta_g[0] + self.omega_max * (t - t1),
            }
        } else {
            // (2.8) with s = t_tot − t: the mirror image of the first section.
            let (a, b) = (self.alpha3, self.beta3);
            let s = total - t;
            let d = s - b;
            let w = a / 3.0 * d * d * d - a * b * b * s + a / 3.0 * b * b * b;
            let w_dot = -(a * d * d - a * b * b);
            let w_ddot = 2.0 * a * d;
            let tail = a / 12.0 * d.powi(4) - 0.5 * a * b * b * s * s + a / 3.0 * b.powi(3) * s
                - a / 12.0 * b.powi(4);
            ProfileSample {
                w,
                w_dot,
                w_ddot,
                angle: self.theta_g.iter().sum::<f64>() - tail,
            }
        }
    }
}

/// A validated sub-rotation: unit axis plus its profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    pub axis: Vec3,
    pub profile: SpeedProfile,
    /// Start time relative to the maneuver start, s.
    pub start_s: f64,
}

/// A validated maneuver: segments laid end to end in time.
#[derive(Debug, Clone, PartialEq)]
pub struct ManeuverPlan {
    pub name: String,
    pub segments: Vec<Segment>,
    pub duration_s: f64,
}

/// The body-frame reference at one time.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Reference {
    /// ω_d in B, rad/s.
    pub omega_d: Vec3,
    /// ω̇_d in B, rad/s².
    pub omega_d_dot: Vec3,
    /// ω̈_d in B, rad/s³.
    pub omega_d_ddot: Vec3,
    /// Flip axis a_f of the active (or last) sub-rotation, unit vector in B.
    pub axis: Vec3,
    /// Index of that sub-rotation.
    pub segment: usize,
    /// Angle of that sub-rotation's profile accumulated so far, rad.
    pub segment_angle_rad: f64,
}

impl Maneuver {
    /// Validates every field; errors name the field, e.g. `segments[1].omega_max_rad_s`.
    pub fn plan(&self) -> FieldResult<ManeuverPlan> {
        if self.segments.is_empty() || self.segments.len() > MAX_SEGMENTS {
            return Err(FieldError::new(
                "segments",
                format!("{} sub-rotations", self.segments.len()),
                format!("1 to {MAX_SEGMENTS} sub-rotations"),
            ));
        }
        let mut segments = Vec::with_capacity(self.segments.len());
        let mut start = 0.0;
        for (i, s) in self.segments.iter().enumerate() {
            let seg = s
                .validate()
                .map_err(|e| e.within(&format!("segments[{i}]")))?;
            let profile = SpeedProfile::new(s.theta_g_rad, s.omega_max_rad_s);
            segments.push(Segment {
                axis: seg,
                profile,
                start_s: start,
            });
            start += profile.duration();
        }
        Ok(ManeuverPlan {
            name: self.name.clone(),
            segments,
            duration_s: start,
        })
    }
}

impl Described for SubRotation {
    const SETTINGS: &'static [Setting] = &[
        // Any finite, non-zero vector (normalised on validation): no range of
        // its own beyond finiteness; the non-zero check is a relation below.
        Setting::axes("axis", "rotation axis a_f", "", -f64::MAX, f64::MAX)
            .doc("Body-fixed rotation axis, any non-zero vector (normalised); reverse it to rotate the other way")
            .eq("Definition 5.1"),
        Setting::axes("theta_g_rad", "θ_g", "rad", 0.0, MAX_ANGLE_RAD)
            .doc("Angles of the acceleration, plateau and deceleration sections [θ_g1, θ_g2, θ_g3]; θ_g1 and θ_g3 greater than 0.001 rad")
            .eq("(2.6)–(2.9)"),
        Setting::real("omega_max_rad_s", "ω_max (plateau speed)", "rad/s", 0.1, MAX_OMEGA_RAD_S)
            .doc("Plateau speed of the profile (the gyro range is checked by the feasibility report)")
            .eq("(2.7)"),
    ];

    /// The axis is not zero; the acceleration and deceleration angles are
    /// greater than [`MIN_RAMP_ANGLE_RAD`].
    fn check_relations(&self) -> FieldResult<()> {
        if norm(self.axis) < 1e-6 {
            return Err(FieldError::new(
                "axis",
                format!("{:?}", self.axis),
                "a finite non-zero vector",
            ));
        }
        for k in [0, 2] {
            let v = self.theta_g_rad[k];
            if v <= MIN_RAMP_ANGLE_RAD {
                return Err(FieldError::new(
                    format!("theta_g_rad[{k}]"),
                    v,
                    range_text(MIN_RAMP_ANGLE_RAD, MAX_ANGLE_RAD, true, "rad"),
                ));
            }
        }
        Ok(())
    }
}

impl Default for SubRotation {
    /// One flip about b1: 2 rad to accelerate and to decelerate, the rest of
    /// 2π on the plateau at 25 rad/s.
    fn default() -> Self {
        SubRotation {
            axis: [1.0, 0.0, 0.0],
            theta_g_rad: [2.0, 2.0 * std::f64::consts::PI - 4.0, 2.0],
            omega_max_rad_s: 25.0,
        }
    }
}

impl SubRotation {
    /// Checks every field ([`Described`]); the unit rotation axis.
    fn validate(&self) -> FieldResult<Vec3> {
        validate(self)?;
        Ok(scale(self.axis, 1.0 / norm(self.axis)))
    }

    /// The validated unit axis and speed profile of this sub-rotation on
    /// its own (a flapping-wing flip flies one).
    pub fn plan_segment(&self) -> FieldResult<(Vec3, SpeedProfile)> {
        let axis = self.validate()?;
        Ok((
            axis,
            SpeedProfile::new(self.theta_g_rad, self.omega_max_rad_s),
        ))
    }
}

impl ManeuverPlan {
    /// Reference at `t` seconds after the maneuver start. After the end it
    /// is zero with the last segment's axis (DR-1 tracks ω_d = 0).
    pub fn reference(&self, t: f64) -> Reference {
        let mut idx = 0;
        for (i, s) in self.segments.iter().enumerate() {
            if t >= s.start_s {
                idx = i;
            }
        }
        let seg = &self.segments[idx];
        let p = seg.profile.sample(t - seg.start_s);
        Reference {
            omega_d: scale(seg.axis, p.w),
            omega_d_dot: scale(seg.axis, p.w_dot),
            omega_d_ddot: scale(seg.axis, p.w_ddot),
            axis: seg.axis,
            segment: idx,
            segment_angle_rad: p.angle,
        }
    }

    /// ω_d alone at `t` (the physics-rate metrics need nothing else): the
    /// same values as [`ManeuverPlan::reference`], without the derivatives.
    #[inline]
    pub fn omega_d(&self, t: f64) -> Vec3 {
        let mut seg = &self.segments[0];
        for s in &self.segments[1..] {
            if t >= s.start_s {
                seg = s;
            }
        }
        scale(seg.axis, seg.profile.speed(t - seg.start_s))
    }

    /// Total angle of every sub-rotation, rad.
    pub fn total_angle_rad(&self) -> f64 {
        self.segments
            .iter()
            .map(|s| s.profile.theta_g.iter().sum::<f64>())
            .sum()
    }

    /// Largest plateau speed of any sub-rotation, rad/s.
    pub fn omega_max_rad_s(&self) -> f64 {
        self.segments
            .iter()
            .map(|s| s.profile.omega_max)
            .fold(0.0, f64::max)
    }
}

/// q_u of (2.73): the rotation taking b1 onto the flip axis `a` (shortest arc).
pub fn axis_alignment(a: Vec3) -> Quat {
    let b1 = [1.0, 0.0, 0.0];
    let c = crate::math::cross(b1, a);
    let d = crate::math::dot(b1, a);
    if d < -1.0 + 1e-12 {
        // a = −b1: half turn about b3 keeps b3 and reverses b1.
        return Quat::from_axis_angle([0.0, 0.0, 1.0], std::f64::consts::PI);
    }
    Quat([1.0 + d, c[0], c[1], c[2]]).normalized()
}

/// Generalized flipping angle (2.73)–(2.74) in (−π, π]: with q_rel the attitude
/// relative to the sub-rotation's start and q_u from [`axis_alignment`],
/// q' = q_u⁻¹ ⊗ q_rel ⊗ q_u (the rotation re-expressed so that a_f is b1) and
/// θ_g = atan2(2(q0'q1' + q2'q3'), q0'² − q1'² − q2'² + q3'²).
/// The caller unwraps it over time.
pub fn flipping_angle(q_rel: Quat, q_u: Quat) -> f64 {
    let [q0, q1, q2, q3] = q_u.conj().hamilton(q_rel).hamilton(q_u).0;
    (2.0 * (q0 * q1 + q2 * q3)).atan2(q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3)
}

/// Unwraps a wrapped angle sample against the previous unwrapped value.
pub fn unwrap_angle(previous_unwrapped: f64, wrapped: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut d = wrapped - previous_unwrapped.rem_euclid(two_pi);
    d = (d + std::f64::consts::PI).rem_euclid(two_pi) - std::f64::consts::PI;
    previous_unwrapped + d
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn triple() -> SpeedProfile {
        SpeedProfile::new([PI, 4.0 * PI, PI], 30.0)
    }

    #[test]
    fn profile_integrates_to_total_angle() {
        for p in [triple(), SpeedProfile::new([0.7, 0.0, 1.9], 12.0)] {
            // Composite Simpson over each section separately (the profile is smooth inside each).
            let mut integral = 0.0;
            let mut t0 = 0.0;
            for tau in p.tau {
                let n = 2000;
                let h = tau / n as f64;
                let mut s = p.sample(t0).w + p.sample(t0 + tau).w;
                for k in 1..n {
                    let w = if k % 2 == 1 { 4.0 } else { 2.0 };
                    s += w * p.sample(t0 + k as f64 * h).w;
                }
                integral += s * h / 3.0;
                t0 += tau;
            }
            let total: f64 = p.theta_g.iter().sum();
            assert!(
                (integral - total).abs() < 1e-9 * total,
                "{integral} vs {total}"
            );
            // The closed-form angle agrees too.
            assert!((p.sample(p.duration() - 1e-12).angle - total).abs() < 1e-9);
        }
    }

    #[test]
    fn profile_is_continuous_at_joints() {
        let p = triple();
        for tj in [p.tau[0], p.tau[0] + p.tau[1]] {
            let a = p.sample(tj - 1e-9);
            let b = p.sample(tj + 1e-9);
            assert!((a.w - b.w).abs() < 1e-6, "ω jump at {tj}");
            assert!((a.w_dot - b.w_dot).abs() < 1e-5, "ω̇ jump at {tj}");
        }
        // Starts and ends at rest with zero acceleration.
        assert_eq!(p.sample(0.0).w, 0.0);
        let end = p.sample(p.duration() - 1e-12);
        assert!(end.w.abs() < 1e-9 && end.w_dot.abs() < 1e-6);
    }

    #[test]
    fn fast_speed_path_matches_full_sample() {
        let p = triple();
        for k in 0..=1000 {
            let t = p.duration() * (k as f64 / 1000.0) * 1.01 - 0.001;
            assert_eq!(p.speed(t), p.sample(t).w, "t = {t}");
        }
    }

    #[test]
    fn peak_acceleration_matches_closed_form() {
        let p = triple();
        let peak = p.sample(p.tau[0] / 2.0).w_dot;
        assert!((peak - 0.75 * 900.0 / PI).abs() < 1e-9);
        assert!((p.peak_acceleration()[0] - peak).abs() < 1e-9);
    }

    #[test]
    fn flip_angle_measures_rotation_about_oblique_axis() {
        let a = [FRAC, FRAC, 0.0];
        let qu = axis_alignment(a);
        let mut prev = 0.0;
        for k in 1..=300 {
            let th = k as f64 * 6.0 * PI / 300.0;
            let q = Quat::from_axis_angle(a, th);
            prev = unwrap_angle(prev, flipping_angle(q, qu));
            assert!((prev - th).abs() < 1e-9, "{prev} vs {th}");
        }
    }
    const FRAC: f64 = std::f64::consts::FRAC_1_SQRT_2;

    #[test]
    fn bad_segment_names_its_field() {
        let m = Maneuver {
            name: "x".into(),
            segments: vec![
                SubRotation {
                    axis: [1.0, 0.0, 0.0],
                    theta_g_rad: [1.0, 1.0, 1.0],
                    omega_max_rad_s: 20.0,
                },
                SubRotation {
                    axis: [1.0, 0.0, 0.0],
                    theta_g_rad: [1.0, 1.0, 1.0],
                    omega_max_rad_s: -3.0,
                },
            ],
        };
        let e = m.plan().unwrap_err();
        assert_eq!(e.field, "segments[1].omega_max_rad_s");
    }

    proptest::proptest! {
        #[test]
        fn profile_properties(t1 in 0.05f64..10.0, t2 in 0.0f64..20.0, t3 in 0.05f64..10.0, w in 1.0f64..60.0,
                              ax in -1.0f64..1.0, ay in -1.0f64..1.0, az in -1.0f64..1.0) {
            proptest::prop_assume!(ax * ax + ay * ay + az * az > 0.01);
            let m = Maneuver { name: "p".into(), segments: vec![SubRotation { axis: [ax, ay, az], theta_g_rad: [t1, t2, t3], omega_max_rad_s: w }] };
            let plan = m.plan().unwrap();
            let seg = plan.segments[0];
            let p = seg.profile;
            // closed-form angle at the end equals the sum of sections
            let total = t1 + t2 + t3;
            proptest::prop_assert!((p.sample(p.duration() * (1.0 - 1e-15)).angle - total).abs() < 1e-9 * total.max(1.0));
            // continuity of ω and ω̇ at joints
            for tj in [p.tau[0], p.tau[0] + p.tau[1]] {
                let (a, b) = (p.sample(tj - 1e-10), p.sample(tj + 1e-10));
                proptest::prop_assert!((a.w - b.w).abs() < 1e-6 * w);
                proptest::prop_assert!((a.w_dot - b.w_dot).abs() < 1e-4 * p.peak_acceleration()[0].max(1.0));
            }
            // peak acceleration closed form
            let peak = p.sample(p.tau[0] / 2.0).w_dot;
            proptest::prop_assert!((peak - 0.75 * w * w / t1).abs() < 1e-9 * peak.max(1.0));
            // never exceeds ω_max, never negative
            for k in 0..200 {
                let s = p.sample(p.duration() * k as f64 / 200.0);
                proptest::prop_assert!(s.w >= -1e-12 && s.w <= w * (1.0 + 1e-12));
            }
            // the body-frame reference is along the unit axis
            let r = plan.reference(p.tau[0]);
            proptest::prop_assert!((norm(r.axis) - 1.0).abs() < 1e-12);
        }
    }
}
