//! Camera placement: presets framed on the scene bounds, or explicit.

use crate::error::{RenderError, RenderResult};
use crate::math::{M4, V3, v3};
use crate::request::{CameraPreset, CameraSpec, DEFAULT_VFOV_DEG};

/// A resolved pinhole camera in N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Camera {
    pub eye: V3,
    pub target: V3,
    pub up: V3,
    pub vfov_rad: f64,
    pub near: f64,
    pub far: f64,
}

impl Camera {
    pub fn view_proj(&self, aspect: f64) -> M4 {
        let view = M4::look_at(self.eye, self.target, self.up);
        let proj = M4::perspective(self.vfov_rad, aspect, self.near, self.far);
        proj.mul(&view)
    }
}

/// Axis-aligned box in N, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bounds {
    pub min: V3,
    pub max: V3,
}

impl Bounds {
    pub fn center(&self) -> V3 {
        (self.min + self.max) * 0.5
    }
    pub fn corners(&self) -> [V3; 8] {
        let (a, b) = (self.min, self.max);
        [
            v3(a.x, a.y, a.z),
            v3(b.x, a.y, a.z),
            v3(a.x, b.y, a.z),
            v3(b.x, b.y, a.z),
            v3(a.x, a.y, b.z),
            v3(b.x, a.y, b.z),
            v3(a.x, b.y, b.z),
            v3(b.x, b.y, b.z),
        ]
    }
}

/// True when the side preset looks along n1 (the data spread more along n2
/// than along n1); otherwise it looks along +n2.
pub(crate) fn side_looks_along_n1(bounds: &Bounds) -> bool {
    let e = bounds.max - bounds.min;
    e.y > e.x * 1.05
}

/// Where the follow camera looks: the vehicle position and heading at the frame time.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FollowTarget {
    pub pos: V3,
    /// Horizontal unit heading.
    pub heading: V3,
    /// Distance from the vehicle, m.
    pub distance: f64,
}

fn dir_from_az_el(az_deg: f64, el_deg: f64) -> V3 {
    let (az, el) = (az_deg.to_radians(), el_deg.to_radians());
    v3(az.cos() * el.cos(), az.sin() * el.cos(), el.sin())
}

/// Distance along `dir_to_eye` from `target` at which every corner of
/// `bounds` is inside the frustum (with a margin).
fn fit_distance(
    bounds: &Bounds,
    target: V3,
    dir_to_eye: V3,
    up: V3,
    vfov: f64,
    aspect: f64,
) -> f64 {
    let f = -dir_to_eye;
    let s = f.cross(up).normalized_or(f.any_perpendicular());
    let u = s.cross(f);
    let margin = 0.88;
    let tan_v = (0.5 * vfov).tan() * margin;
    let tan_h = tan_v * aspect;
    let mut d: f64 = 0.0;
    for p in bounds.corners() {
        let r = p - target;
        let depth = r.dot(f);
        d = d.max(r.dot(s).abs() / tan_h - depth);
        d = d.max(r.dot(u).abs() / tan_v - depth);
    }
    d.max(0.05)
}

fn clip_planes(bounds: &Bounds, eye: V3, target: V3) -> (f64, f64) {
    let f = (target - eye).normalized_or(-V3::Z);
    let mut far: f64 = 0.0;
    for p in bounds.corners() {
        far = far.max((p - eye).dot(f));
    }
    let far = (far * 1.5).max(1.0);
    (far / 2000.0, far)
}

/// Resolves `spec` for a scene with `bounds` and an image of `aspect` (w/h).
pub(crate) fn resolve(
    spec: &CameraSpec,
    bounds: &Bounds,
    aspect: f64,
    follow: Option<FollowTarget>,
) -> RenderResult<Camera> {
    let vfov = DEFAULT_VFOV_DEG.to_radians();
    let target = bounds.center();
    let preset = |dir: V3, up: V3, target: V3| {
        let d = fit_distance(bounds, target, dir, up, vfov, aspect);
        let eye = target + dir * d;
        let (near, far) = clip_planes(bounds, eye, target);
        Camera {
            eye,
            target,
            up,
            vfov_rad: vfov,
            near,
            far,
        }
    };
    match spec {
        CameraSpec::Preset(CameraPreset::Side) => {
            // From −n2 (n1 to the right), or from +n1 (n2 to the right).
            let az = if side_looks_along_n1(bounds) {
                0.0
            } else {
                -90.0
            };
            Ok(preset(dir_from_az_el(az, 5.0), V3::Z, target))
        }
        CameraSpec::Preset(CameraPreset::Oblique) => {
            Ok(preset(dir_from_az_el(-120.0, 25.0), V3::Z, target))
        }
        CameraSpec::Preset(CameraPreset::Top) => Ok(preset(V3::Z, V3::Y, target)),
        CameraSpec::Preset(CameraPreset::Follow) => {
            let Some(ft) = follow else {
                return Ok(preset(dir_from_az_el(-120.0, 25.0), V3::Z, target));
            };
            // Behind the vehicle, 35° to its right and 20° up: a three-quarter view.
            let (el, az) = (20f64.to_radians(), (-35f64).to_radians());
            let back = -ft.heading;
            let back = back * az.cos() + V3::Z.cross(back) * az.sin();
            let dir = (back * el.cos() + V3::Z * el.sin()).normalized_or(V3::Z);
            let eye = ft.pos + dir * ft.distance;
            let (near, far) = clip_planes(bounds, eye, ft.pos);
            Ok(Camera {
                eye,
                target: ft.pos,
                up: V3::Z,
                vfov_rad: vfov,
                near: near.min(ft.distance * 0.05),
                far: far.max(ft.distance * 4.0),
            })
        }
        CameraSpec::Explicit(c) => {
            let eye = V3::from_array(c.eye_world_m);
            let target = V3::from_array(c.target_world_m);
            let up = V3::from_array(c.up_world);
            if !eye.is_finite() {
                return Err(RenderError::bad_field(
                    "camera.eye_world_m",
                    format!("{:?}", c.eye_world_m),
                    "finite metres",
                ));
            }
            if !target.is_finite() || (target - eye).length() < 1e-6 {
                return Err(RenderError::bad_field(
                    "camera.target_world_m",
                    format!("{:?}", c.target_world_m),
                    "finite and at least 1e-6 m from the eye",
                ));
            }
            let f = (target - eye).normalized_or(V3::X);
            let up_n = up.normalized_or(V3::ZERO);
            if !up.is_finite() || up_n == V3::ZERO || f.cross(up_n).length() < 1e-6 {
                return Err(RenderError::bad_field(
                    "camera.up_world",
                    format!("{:?}", c.up_world),
                    "non-zero, not parallel to target - eye",
                ));
            }
            if !(1.0..=120.0).contains(&c.vfov_deg) {
                return Err(RenderError::bad_field(
                    "camera.vfov_deg",
                    c.vfov_deg,
                    "1..=120 degrees",
                ));
            }
            let (near, far) = clip_planes(bounds, eye, target);
            let dist = (target - eye).length();
            Ok(Camera {
                eye,
                target,
                up: up_n,
                vfov_rad: c.vfov_deg.to_radians(),
                near: near.min(dist * 0.01),
                far: far.max(dist * 4.0),
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::request::ExplicitCamera;

    fn bounds() -> Bounds {
        Bounds {
            min: v3(-1.0, -0.5, 0.0),
            max: v3(1.0, 0.5, 2.0),
        }
    }

    fn all_corners_visible(cam: &Camera, b: &Bounds, aspect: f64) -> bool {
        let vp = cam.view_proj(aspect);
        b.corners().iter().all(|&p| {
            let c = vp.transform_point4(p);
            let (x, y, z) = (c[0] / c[3], c[1] / c[3], c[2] / c[3]);
            c[3] > 0.0 && x.abs() <= 1.0 && y.abs() <= 1.0 && (0.0..=1.0).contains(&z)
        })
    }

    #[test]
    fn presets_frame_the_whole_scene() {
        for p in [
            CameraPreset::Side,
            CameraPreset::Oblique,
            CameraPreset::Top,
            CameraPreset::Follow,
        ] {
            for aspect in [16.0 / 9.0, 1.0, 0.5] {
                let cam = resolve(&p.into(), &bounds(), aspect, None).unwrap();
                assert!(
                    all_corners_visible(&cam, &bounds(), aspect),
                    "{p:?} {aspect}"
                );
            }
        }
    }

    #[test]
    fn side_view_turns_to_look_across_the_wider_spread() {
        let b = Bounds {
            min: v3(-0.2, -2.0, 0.0),
            max: v3(0.2, 2.0, 1.0),
        };
        let cam = resolve(&CameraPreset::Side.into(), &b, 16.0 / 9.0, None).unwrap();
        let f = (cam.target - cam.eye).normalized_or(V3::ZERO);
        assert!(f.x < -0.99, "{f:?}");
    }

    #[test]
    fn side_view_looks_along_plus_n2() {
        let cam = resolve(&CameraPreset::Side.into(), &bounds(), 16.0 / 9.0, None).unwrap();
        let f = (cam.target - cam.eye).normalized_or(V3::ZERO);
        assert!(f.y > 0.99, "{f:?}");
    }

    #[test]
    fn explicit_camera_is_validated_per_field() {
        let good = ExplicitCamera {
            eye_world_m: [3.0, -3.0, 2.0],
            target_world_m: [0.0, 0.0, 1.0],
            up_world: [0.0, 0.0, 1.0],
            vfov_deg: 40.0,
        };
        assert!(resolve(&good.into(), &bounds(), 1.5, None).is_ok());
        let cases = [
            (
                ExplicitCamera {
                    vfov_deg: 0.5,
                    ..good
                },
                "camera.vfov_deg",
            ),
            (
                ExplicitCamera {
                    target_world_m: good.eye_world_m,
                    ..good
                },
                "camera.target_world_m",
            ),
            (
                ExplicitCamera {
                    up_world: [0.0; 3],
                    ..good
                },
                "camera.up_world",
            ),
            (
                ExplicitCamera {
                    eye_world_m: [f64::NAN, 0.0, 0.0],
                    ..good
                },
                "camera.eye_world_m",
            ),
        ];
        for (cam, field) in cases {
            match resolve(&cam.into(), &bounds(), 1.5, None) {
                Err(RenderError::BadField { field: f, .. }) => assert_eq!(f, field),
                other => panic!("expected BadField {field}, got {other:?}"),
            }
        }
    }
}
