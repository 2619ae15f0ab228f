//! Figures computed from runs: the per-maneuver and whole-run metrics
//! (MODEL.md §4), persistent excitation of the adaptive controllers'
//! regressors, and the bake-off of several controllers over seeds or over
//! truth vehicles drawn from an uncertainty set (Monte Carlo).

mod bakeoff;
mod excitation;
mod metrics;
mod monte_carlo;

pub use bakeoff::{BakeOff, ControllerResult, MAX_RUNS, Stats, bake_off};
pub use excitation::{
    AxisExcitation, PeFigures, excitation_of_run, pe_figures, pe_from_internals,
    symmetric_eigenvalues,
};
pub use metrics::{
    AXIS_SATURATION_DEFINITION, ManeuverMetrics, Metrics, MetricsSettings, RhoWindow,
    SETTLE_DEFINITION,
};
pub use monte_carlo::{
    MAX_DRAWS, MAX_FLIGHTS, MonteCarlo, MonteCarloResult, Quantiles, check_draws, monte_carlo,
    quantile,
};
