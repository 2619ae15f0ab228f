//! The certificate input the lmi tools start from: the Crazyflie 1.0 flipping
//! about b1 with a hand-picked gain set inside Table 3.1 (SI units).

use aerobat_lmi::CertificateInput;

/// Crazyflie 1.0 principal inertia, flip about b1, ω_max = 32 rad/s.
pub fn crazyflie1_flip_b1() -> CertificateInput {
    CertificateInput {
        inertia_kg_m2: [1.395e-5, 1.436e-5, 2.173e-5],
        flip_axis: [1.0, 0.0, 0.0],
        k_p: [2e-3, 2e-3, 1e-3],
        k_i: [4e-5, 4e-5, 4e-5],
        lambda_per_s: 150.0,
        gamma_per_s: 170.0,
        omega_max_rad_s: 32.0,
        omega_min_rad_s: 0.0,
    }
}
