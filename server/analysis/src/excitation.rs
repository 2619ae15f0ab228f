//! The persistent-excitation figures (4.50)–(4.52) of a run: computed by
//! [`excitation_of_run`] from the regressor the adaptive controllers record
//! (`Run.internals`), over the run's maneuver phases.

use aerobat_sim::analysis::{AxisExcitation, excitation_of_run};
use aerobat_sim::{Phase, Run};

/// Default window T0 of the PE figures, s (Table 4.1's value for the triple
/// and the mixed flip).
pub const PE_T0_S: f64 = 0.35;

/// PE figures (4.50)–(4.52) of the run's recorded regressor over its
/// maneuver phases, window `t0` s (empty when the controller records none).
pub fn excitation(run: &Run, t0: f64) -> Vec<AxisExcitation> {
    let Some(int) = &run.internals else {
        return Vec::new();
    };
    let spans: Vec<(f64, f64)> = run
        .phases
        .iter()
        .filter(|p| p.phase == Phase::Maneuver)
        .map(|p| (p.start_s, p.end_s))
        .collect();
    excitation_of_run(int, &spans, 1.0 / run.telemetry_rate_hz, t0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flown(text: &str) -> Run {
        let cfg = crate::config::parse_text(text).expect("the preset parses");
        aerobat_sim::simulate(&cfg).expect("flies")
    }

    #[test]
    fn figures_cover_the_maneuver_phases_of_a_regressor_run() {
        let run = flown(include_str!("../../../assets/presets/gains/adaptive.json"));
        let figures = excitation(&run, PE_T0_S);
        assert!(!figures.is_empty());
        for f in &figures {
            assert_eq!(f.t0_s, PE_T0_S);
            assert!(f.rho1 <= f.rho2, "{f:?}");
        }
        // A longer window holds fewer of them.
        let wide = excitation(&run, 4.0 * PE_T0_S);
        let windows = |v: &[AxisExcitation]| v.iter().map(|f| f.windows).sum::<usize>();
        assert!(windows(&wide) < windows(&figures));
        // No regressor, no figures.
        let lin = flown(include_str!("../../../assets/presets/gains/linear.json"));
        assert!(excitation(&lin, PE_T0_S).is_empty());
    }
}
