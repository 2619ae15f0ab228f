//! Argument values shared by several sub-commands.

use clap::ValueEnum;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PlantArg {
    Ideal,
    Lti,
    Ltv4,
    Ltv5,
    Rotor,
}

impl PlantArg {
    /// The actuator model's name (`ActuatorConfig::default_named`).
    pub fn name(self) -> &'static str {
        match self {
            PlantArg::Ideal => "ideal",
            PlantArg::Lti => "lti",
            PlantArg::Ltv4 => "ltv4",
            PlantArg::Ltv5 => "ltv5",
            PlantArg::Rotor => "rotor",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SensorsArg {
    Ideal,
    Real,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SummaryArg {
    Table,
    Json,
}
