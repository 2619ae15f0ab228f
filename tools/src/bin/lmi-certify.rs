//! Prints the Proposition 2.5 certificate of a Crazyflie 1.0 gain set as JSON.
//! `cargo run -p aerobat-lmi --release --example certify`

use aerobat_lmi::{CertificateInput, CertifySettings, certify};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut input = CertificateInput {
        inertia_kg_m2: [1.395e-5, 1.436e-5, 2.173e-5],
        flip_axis: [1.0, 0.0, 0.0],
        k_p: [2e-3, 2e-3, 1e-3],
        k_i: [4e-5, 4e-5, 4e-5],
        lambda_per_s: 150.0,
        gamma_per_s: 170.0,
        omega_max_rad_s: 32.0,
        omega_min_rad_s: 0.0,
    };
    if let Some(kp) = std::env::args().nth(1) {
        input.k_p[0] = kp.parse()?;
    }
    let cert = certify(&input, &CertifySettings::default())?;
    println!("{}", serde_json::to_string_pretty(&cert)?);
    Ok(())
}
