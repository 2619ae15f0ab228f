//! Prints the Proposition 2.5 certificate of a Crazyflie 1.0 gain set as JSON.
//! `target/release/lmi-certify [K_P,1]` (a first argument overrides K_P on b1).

use aerobat_lmi::{CertifySettings, certify};
use aerobat_tools::certificate_inputs::crazyflie1_flip_b1;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut input = crazyflie1_flip_b1();
    if let Some(kp) = std::env::args().nth(1) {
        input.k_p[0] = kp.parse()?;
    }
    let cert = certify(&input, &CertifySettings::default())?;
    println!("{}", serde_json::to_string_pretty(&cert)?);
    Ok(())
}
