//! Small fixed-size linear algebra for the simulator: 3-vectors, diagonal
//! matrices and scalar-first Hamilton quaternions. Stack-only, no allocation.

/// A 3-vector `[x, y, z]`.
pub type Vec3 = [f64; 3];

/// Component-wise sum.
#[inline]
pub fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// Component-wise difference `a − b`.
#[inline]
pub fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Scalar multiple.
#[inline]
pub fn scale(a: Vec3, s: f64) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// `a + s·b`.
#[inline]
pub fn axpy(a: Vec3, s: f64, b: Vec3) -> Vec3 {
    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
}

/// Component-wise product (a diagonal matrix times a vector).
#[inline]
pub fn hadamard(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] * b[0], a[1] * b[1], a[2] * b[2]]
}

/// Dot product.
#[inline]
pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Cross product `a × b`.
#[inline]
pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Euclidean norm.
#[inline]
pub fn norm(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

/// `a / |a|`, or `None` for a (near-)zero vector — never a NaN.
#[inline]
pub fn normalized(a: Vec3) -> Option<Vec3> {
    let n = norm(a);
    if n > 1e-12 && n.is_finite() {
        Some(scale(a, 1.0 / n))
    } else {
        None
    }
}

/// True when every component is finite.
#[inline]
pub fn is_finite(a: Vec3) -> bool {
    a.iter().all(|x| x.is_finite())
}

/// A 3×3 matrix stored by rows.
pub type Mat3 = [[f64; 3]; 3];

/// `Aᵀ B`.
pub fn mat_tmul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = a[0][i] * b[0][j] + a[1][i] * b[1][j] + a[2][i] * b[2][j];
        }
    }
    m
}

/// `A v`.
pub fn mat_vec(a: &Mat3, v: Vec3) -> Vec3 {
    [dot(a[0], v), dot(a[1], v), dot(a[2], v)]
}

/// The vee map of the skew part: ((A − Aᵀ)/2)^∨.
pub fn vee_skew(a: &Mat3) -> Vec3 {
    [
        0.5 * (a[2][1] - a[1][2]),
        0.5 * (a[0][2] - a[2][0]),
        0.5 * (a[1][0] - a[0][1]),
    ]
}

/// Scalar-first Hamilton quaternion `[q0, q1, q2, q3]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quat(pub [f64; 4]);

impl Quat {
    pub const IDENTITY: Quat = Quat([1.0, 0.0, 0.0, 0.0]);

    /// Rotation by `angle_rad` about the unit vector `axis`.
    pub fn from_axis_angle(axis: Vec3, angle_rad: f64) -> Quat {
        let (s, c) = (0.5 * angle_rad).sin_cos();
        Quat([c, axis[0] * s, axis[1] * s, axis[2] * s])
    }

    /// Hamilton product `self ⊗ r`.
    #[inline]
    pub fn hamilton(self, r: Quat) -> Quat {
        let [a0, a1, a2, a3] = self.0;
        let [b0, b1, b2, b3] = r.0;
        Quat([
            a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
            a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
            a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
            a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0,
        ])
    }

    /// Conjugate (the inverse of a unit quaternion).
    #[inline]
    pub fn conj(self) -> Quat {
        let [a, b, c, d] = self.0;
        Quat([a, -b, -c, -d])
    }

    #[inline]
    pub fn norm(self) -> f64 {
        self.0.iter().map(|x| x * x).sum::<f64>().sqrt()
    }

    /// Unit quaternion in the same direction; identity if degenerate.
    #[inline]
    pub fn normalized(self) -> Quat {
        let n = self.norm();
        if n > 1e-12 && n.is_finite() {
            let s = 1.0 / n;
            Quat(self.0.map(|x| x * s))
        } else {
            Quat::IDENTITY
        }
    }

    /// Rotates `v` from the body frame to the world frame: `q ⊗ [0,v] ⊗ q*`.
    #[inline]
    pub fn rotate(self, v: Vec3) -> Vec3 {
        let [w, x, y, z] = self.0;
        let u = [x, y, z];
        let t = scale(cross(u, v), 2.0);
        add(add(v, scale(t, w)), cross(u, t))
    }

    /// Rotates `v` from the world frame into the body frame.
    #[inline]
    pub fn rotate_inv(self, v: Vec3) -> Vec3 {
        self.conj().rotate(v)
    }

    /// Quaternion kinematics (2.2): q̇ = ½ q ⊗ [0, ω], ω in the body frame.
    #[inline]
    pub fn derivative(self, omega_body: Vec3) -> [f64; 4] {
        // q ⊗ [0, ω] with the zero scalar part multiplied out.
        let [a0, a1, a2, a3] = self.0;
        let [w1, w2, w3] = omega_body;
        [
            -0.5 * (a1 * w1 + a2 * w2 + a3 * w3),
            0.5 * (a0 * w1 + a2 * w3 - a3 * w2),
            0.5 * (a0 * w2 - a1 * w3 + a3 * w1),
            0.5 * (a0 * w3 + a1 * w2 - a2 * w1),
        ]
    }

    /// Third column of the rotation matrix: b3 expressed in the world frame.
    #[inline]
    pub fn b3_world(self) -> Vec3 {
        let [w, x, y, z] = self.0;
        [
            2.0 * (x * z + w * y),
            2.0 * (y * z - w * x),
            w * w - x * x - y * y + z * z,
        ]
    }

    /// Rotation matrix (rows), R·v_body = v_world.
    pub fn to_matrix(self) -> Mat3 {
        let [w, x, y, z] = self.0;
        [
            [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
            ],
            [
                2.0 * (x * y + w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - w * x),
            ],
            [
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                1.0 - 2.0 * (x * x + y * y),
            ],
        ]
    }

    /// The unit quaternion of rotation matrix `m` (rows; columns are the
    /// rotated frame's axes), by Shepperd's method: the largest of the four
    /// squared components is taken from the diagonal, the others from the
    /// off-diagonal sums, so no division by a small number. Scalar part ≥ 0.
    pub fn from_matrix(m: &Mat3) -> Quat {
        let tr = m[0][0] + m[1][1] + m[2][2];
        let q = if tr >= m[0][0] && tr >= m[1][1] && tr >= m[2][2] {
            let s = 2.0 * (1.0 + tr).max(0.0).sqrt();
            [
                0.25 * s,
                (m[2][1] - m[1][2]) / s,
                (m[0][2] - m[2][0]) / s,
                (m[1][0] - m[0][1]) / s,
            ]
        } else if m[0][0] >= m[1][1] && m[0][0] >= m[2][2] {
            let s = 2.0 * (1.0 + m[0][0] - m[1][1] - m[2][2]).max(0.0).sqrt();
            [
                (m[2][1] - m[1][2]) / s,
                0.25 * s,
                (m[0][1] + m[1][0]) / s,
                (m[0][2] + m[2][0]) / s,
            ]
        } else if m[1][1] >= m[2][2] {
            let s = 2.0 * (1.0 + m[1][1] - m[0][0] - m[2][2]).max(0.0).sqrt();
            [
                (m[0][2] - m[2][0]) / s,
                (m[0][1] + m[1][0]) / s,
                0.25 * s,
                (m[1][2] + m[2][1]) / s,
            ]
        } else {
            let s = 2.0 * (1.0 + m[2][2] - m[0][0] - m[1][1]).max(0.0).sqrt();
            [
                (m[1][0] - m[0][1]) / s,
                (m[0][2] + m[2][0]) / s,
                (m[1][2] + m[2][1]) / s,
                0.25 * s,
            ]
        };
        let q = Quat(q).normalized();
        if q.0[0] < 0.0 {
            Quat(q.0.map(|x| -x))
        } else {
            q
        }
    }

    /// Rotation angle in [0, π] of this unit quaternion.
    #[inline]
    pub fn angle(self) -> f64 {
        let v = (self.0[1] * self.0[1] + self.0[2] * self.0[2] + self.0[3] * self.0[3]).sqrt();
        2.0 * v.atan2(self.0[0].abs())
    }

    /// Z-Y-X Euler angles `[φ, θ, ψ]` (roll, pitch, yaw), rad.
    pub fn euler_zyx(self) -> Vec3 {
        let [w, x, y, z] = self.0;
        let roll = (2.0 * (w * x + y * z)).atan2(1.0 - 2.0 * (x * x + y * y));
        [roll, self.pitch_zyx(), self.yaw_zyx()]
    }

    /// The Z-Y-X pitch θ alone (`euler_zyx()[1]`), rad.
    #[inline]
    pub fn pitch_zyx(self) -> f64 {
        let [w, x, y, z] = self.0;
        (2.0 * (w * y - z * x)).clamp(-1.0, 1.0).asin()
    }

    /// (cos ψ, sin ψ) of the Z-Y-X yaw without the angle: the first column
    /// of the rotation matrix projected on n1–n2 and normalised (what
    /// `yaw_zyx` takes the atan2 of); (1, 0) when b1 is vertical.
    #[inline]
    pub fn heading(self) -> (f64, f64) {
        let [w, x, y, z] = self.0;
        let (c, s) = (1.0 - 2.0 * (y * y + z * z), 2.0 * (w * z + x * y));
        let n = (c * c + s * s).sqrt();
        if n > 1e-12 {
            (c / n, s / n)
        } else {
            (1.0, 0.0)
        }
    }

    /// The Z-Y-X yaw ψ alone (`euler_zyx()[2]`), rad.
    #[inline]
    pub fn yaw_zyx(self) -> f64 {
        let [w, x, y, z] = self.0;
        (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z))
    }

    /// Quaternion from Z-Y-X Euler angles.
    pub fn from_euler_zyx(e: Vec3) -> Quat {
        let qz = Quat::from_axis_angle([0.0, 0.0, 1.0], e[2]);
        let qy = Quat::from_axis_angle([0.0, 1.0, 0.0], e[1]);
        let qx = Quat::from_axis_angle([1.0, 0.0, 0.0], e[0]);
        qz.hamilton(qy).hamilton(qx)
    }

    /// Exact integration of q̇ = ½ q ⊗ [0, ω] for constant body rate ω over `dt`.
    #[inline]
    pub fn integrate_body_rate(self, omega_body: Vec3, dt: f64) -> Quat {
        let w = norm(omega_body);
        let angle = w * dt;
        let dq = if angle > 1e-12 {
            Quat::from_axis_angle(scale(omega_body, 1.0 / w), angle)
        } else {
            Quat([
                1.0,
                0.5 * omega_body[0] * dt,
                0.5 * omega_body[1] * dt,
                0.5 * omega_body[2] * dt,
            ])
        };
        self.hamilton(dq).normalized()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_matches_axis_angle() {
        let q = Quat::from_axis_angle([1.0, 0.0, 0.0], std::f64::consts::FRAC_PI_2);
        let v = q.rotate([0.0, 1.0, 0.0]);
        assert!((v[2] - 1.0).abs() < 1e-15 && v[1].abs() < 1e-15);
        let b3 = q.b3_world();
        let r = q.rotate([0.0, 0.0, 1.0]);
        for i in 0..3 {
            assert!((b3[i] - r[i]).abs() < 1e-15);
        }
    }

    #[test]
    fn matrix_matches_rotate() {
        let q = Quat::from_euler_zyx([0.4, -0.7, 2.0]);
        let m = q.to_matrix();
        let v = [0.3, -1.2, 0.8];
        let a = mat_vec(&m, v);
        let b = q.rotate(v);
        for i in 0..3 {
            assert!((a[i] - b[i]).abs() < 1e-14);
        }
    }

    #[test]
    fn matrix_round_trip_in_every_branch() {
        // Rotations near 0, near π about each axis, and a generic one.
        for (axis, angle) in [
            ([0.3, -0.5, 0.8], 0.2),
            ([1.0, 0.0, 0.0], 3.1),
            ([0.0, 1.0, 0.0], 3.0),
            ([0.0, 0.0, 1.0], 3.0),
            ([0.6, 0.0, -0.8], 2.0),
        ] {
            let n = norm(axis);
            let q = Quat::from_axis_angle(scale(axis, 1.0 / n), angle);
            let back = Quat::from_matrix(&q.to_matrix());
            for i in 0..4 {
                assert!((back.0[i] - q.0[i]).abs() < 1e-12, "{q:?} {back:?}");
            }
        }
    }

    #[test]
    fn euler_round_trip() {
        let e = [0.3, -0.2, 1.1];
        let q = Quat::from_euler_zyx(e);
        let back = q.euler_zyx();
        for i in 0..3 {
            assert!((e[i] - back[i]).abs() < 1e-12);
        }
    }
}
