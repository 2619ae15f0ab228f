//! Flight phases of an aerobatic maneuver (MODEL.md §2.4, Figs. 2.2 and 4.2):
//! hover → climb → maneuver → DR-1 → DR-2 (→ climb of the next maneuver …).

use serde::{Deserialize, Serialize};

/// One flight phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Regular controller holding the start position.
    Hover,
    /// Regular attitude controller, collective thrust raised, for a set time.
    Climb,
    /// Aerobatic controller tracking ω_d(t), thrust at half its maximum.
    Maneuver,
    /// Aerobatic controller with ω_d = 0 for a set time (0.15 s in the seed).
    Dr1,
    /// Regular controller restores hover and stops the fall.
    Dr2,
}

impl Phase {
    /// Numeric code used in the telemetry's `phase` column.
    pub fn code(self) -> u8 {
        match self {
            Phase::Hover => 0,
            Phase::Climb => 1,
            Phase::Maneuver => 2,
            Phase::Dr1 => 3,
            Phase::Dr2 => 4,
        }
    }

    /// Human-readable label.
    pub fn label(self) -> &'static str {
        match self {
            Phase::Hover => "hover",
            Phase::Climb => "climb",
            Phase::Maneuver => "maneuver",
            Phase::Dr1 => "DR-1",
            Phase::Dr2 => "DR-2",
        }
    }

    /// True while the aerobatic (rate) controller is in charge.
    pub fn is_aerobatic(self) -> bool {
        matches!(self, Phase::Maneuver | Phase::Dr1)
    }
}
