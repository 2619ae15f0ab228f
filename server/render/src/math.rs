//! Small linear algebra for the scene: 3-vectors, column-major 4×4 matrices,
//! quaternions. `f64` on the CPU side; converted to `f32` only when vertices
//! and uniforms are written.

use std::ops::{Add, Mul, Neg, Sub};

/// A 3-vector (metres or unit directions, frame named by the caller).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct V3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

pub(crate) const fn v3(x: f64, y: f64, z: f64) -> V3 {
    V3 { x, y, z }
}

impl V3 {
    pub const ZERO: V3 = v3(0.0, 0.0, 0.0);
    pub const X: V3 = v3(1.0, 0.0, 0.0);
    pub const Y: V3 = v3(0.0, 1.0, 0.0);
    pub const Z: V3 = v3(0.0, 0.0, 1.0);

    pub fn from_array(a: [f64; 3]) -> V3 {
        v3(a[0], a[1], a[2])
    }
    pub fn to_f32(self) -> [f32; 3] {
        [self.x as f32, self.y as f32, self.z as f32]
    }
    pub fn dot(self, o: V3) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    pub fn cross(self, o: V3) -> V3 {
        v3(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
    pub fn length(self) -> f64 {
        self.dot(self).sqrt()
    }
    /// Unit vector, or `fallback` when `self` is (nearly) zero or not finite:
    /// never produces NaN.
    pub fn normalized_or(self, fallback: V3) -> V3 {
        let l = self.length();
        if l.is_finite() && l > 1e-12 {
            self * (1.0 / l)
        } else {
            fallback
        }
    }
    /// Some unit vector perpendicular to `self` (which need not be unit).
    pub fn any_perpendicular(self) -> V3 {
        let a = if self.x.abs() < 0.9 { V3::X } else { V3::Y };
        self.cross(a).normalized_or(V3::Z)
    }
    pub fn lerp(self, o: V3, s: f64) -> V3 {
        self + (o - self) * s
    }
    pub fn min(self, o: V3) -> V3 {
        v3(self.x.min(o.x), self.y.min(o.y), self.z.min(o.z))
    }
    pub fn max(self, o: V3) -> V3 {
        v3(self.x.max(o.x), self.y.max(o.y), self.z.max(o.z))
    }
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
}

impl Add for V3 {
    type Output = V3;
    fn add(self, o: V3) -> V3 {
        v3(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}
impl Sub for V3 {
    type Output = V3;
    fn sub(self, o: V3) -> V3 {
        v3(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}
impl Mul<f64> for V3 {
    type Output = V3;
    fn mul(self, s: f64) -> V3 {
        v3(self.x * s, self.y * s, self.z * s)
    }
}
impl Neg for V3 {
    type Output = V3;
    fn neg(self) -> V3 {
        v3(-self.x, -self.y, -self.z)
    }
}

/// Unit quaternion, scalar first, rotating body vectors into the world
/// frame: `v_world = q_world_from_body * v_body`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Quat {
    pub w: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Quat {
    pub const IDENTITY: Quat = Quat {
        w: 1.0,
        x: 0.0,
        y: 0.0,
        z: 0.0,
    };

    /// From `[q0, q1, q2, q3]` (scalar first), normalised; identity when the
    /// input is zero or not finite.
    pub fn from_scalar_first(q: [f64; 4]) -> Quat {
        let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
        if !n.is_finite() || n < 1e-12 {
            return Quat::IDENTITY;
        }
        Quat {
            w: q[0] / n,
            x: q[1] / n,
            y: q[2] / n,
            z: q[3] / n,
        }
    }

    /// Rotation by `angle_rad` about the unit `axis`.
    #[cfg(test)]
    pub fn from_axis_angle(axis: V3, angle_rad: f64) -> Quat {
        let a = axis.normalized_or(V3::Z);
        let (s, c) = (0.5 * angle_rad).sin_cos();
        Quat {
            w: c,
            x: a.x * s,
            y: a.y * s,
            z: a.z * s,
        }
    }

    /// `self * v * conj(self)`.
    pub fn rotate(self, v: V3) -> V3 {
        let u = v3(self.x, self.y, self.z);
        let t = u.cross(v) * 2.0;
        v + t * self.w + u.cross(t)
    }

    /// Normalised linear interpolation along the shorter arc (good enough
    /// between neighbouring telemetry samples).
    pub fn nlerp(self, o: Quat, s: f64) -> Quat {
        let d = self.w * o.w + self.x * o.x + self.y * o.y + self.z * o.z;
        let o = if d < 0.0 {
            Quat {
                w: -o.w,
                x: -o.x,
                y: -o.y,
                z: -o.z,
            }
        } else {
            o
        };
        Quat::from_scalar_first([
            self.w + (o.w - self.w) * s,
            self.x + (o.x - self.x) * s,
            self.y + (o.y - self.y) * s,
            self.z + (o.z - self.z) * s,
        ])
    }
}

/// Column-major 4×4 matrix (`m[col][row]`), as WGSL expects.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct M4 {
    pub m: [[f64; 4]; 4],
}

impl M4 {
    /// Right-handed view matrix looking from `eye` at `target`.
    pub fn look_at(eye: V3, target: V3, up: V3) -> M4 {
        let f = (target - eye).normalized_or(-V3::Z);
        let s = f.cross(up).normalized_or(f.any_perpendicular());
        let u = s.cross(f);
        M4 {
            m: [
                [s.x, u.x, -f.x, 0.0],
                [s.y, u.y, -f.y, 0.0],
                [s.z, u.z, -f.z, 0.0],
                [-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0],
            ],
        }
    }

    /// Right-handed perspective projection with depth in [0, 1] (wgpu).
    pub fn perspective(vfov_rad: f64, aspect: f64, near: f64, far: f64) -> M4 {
        let f = 1.0 / (0.5 * vfov_rad).tan();
        let r = far / (near - far);
        M4 {
            m: [
                [f / aspect, 0.0, 0.0, 0.0],
                [0.0, f, 0.0, 0.0],
                [0.0, 0.0, r, -1.0],
                [0.0, 0.0, r * near, 0.0],
            ],
        }
    }

    pub fn mul(&self, o: &M4) -> M4 {
        let mut out = [[0.0; 4]; 4];
        for (c, col) in out.iter_mut().enumerate() {
            for (r, cell) in col.iter_mut().enumerate() {
                *cell = (0..4).map(|k| self.m[k][r] * o.m[c][k]).sum();
            }
        }
        M4 { m: out }
    }

    /// `self * [p, 1]`, returning the homogeneous result.
    pub fn transform_point4(&self, p: V3) -> [f64; 4] {
        let mut out = [0.0; 4];
        for (r, cell) in out.iter_mut().enumerate() {
            *cell = self.m[0][r] * p.x + self.m[1][r] * p.y + self.m[2][r] * p.z + self.m[3][r];
        }
        out
    }

    pub fn to_f32(self) -> [[f32; 4]; 4] {
        self.m.map(|c| c.map(|x| x as f32))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: V3, b: V3) -> bool {
        (a - b).length() < 1e-9
    }

    #[test]
    fn quaternion_rotates_body_x_to_world_y_for_yaw_90() {
        let q = Quat::from_axis_angle(V3::Z, std::f64::consts::FRAC_PI_2);
        assert!(close(q.rotate(V3::X), V3::Y));
        let q2 = Quat::from_scalar_first([q.w, q.x, q.y, q.z]);
        assert!(close(q2.rotate(V3::Y), -V3::X));
    }

    #[test]
    fn view_projection_maps_target_to_centre() {
        let view = M4::look_at(v3(-3.0, 0.0, 1.0), v3(0.0, 0.0, 1.0), V3::Z);
        let proj = M4::perspective(0.8, 16.0 / 9.0, 0.1, 100.0);
        let c = proj.mul(&view).transform_point4(v3(0.0, 0.0, 1.0));
        assert!((c[0] / c[3]).abs() < 1e-9 && (c[1] / c[3]).abs() < 1e-9);
        let z = c[2] / c[3];
        assert!((0.0..1.0).contains(&z));
        // A point above the target projects to the upper half (y > 0 in NDC).
        let up = proj.mul(&view).transform_point4(v3(0.0, 0.0, 1.5));
        assert!(up[1] / up[3] > 0.0);
        // +n2 is to the left when looking along +n1 with n3 up.
        let left = proj.mul(&view).transform_point4(v3(0.0, 0.5, 1.0));
        assert!(left[0] / left[3] < 0.0);
    }

    #[test]
    fn normalisation_never_yields_nan() {
        assert_eq!(V3::ZERO.normalized_or(V3::Z), V3::Z);
        assert_eq!(Quat::from_scalar_first([0.0; 4]), Quat::IDENTITY);
        assert_eq!(
            Quat::from_scalar_first([f64::NAN, 0.0, 0.0, 0.0]),
            Quat::IDENTITY
        );
    }
}
