//! The schedule of a run's flight phases (MODEL.md §2.4): hover, then per
//! maneuver climb, maneuver, DR-1 and DR-2, every boundary on a control tick.

use super::{ManeuverPlan, Phase};
use crate::config::ResolvedConfig;

/// Phase boundaries of one maneuver, s from the run start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ManeuverTimes {
    pub climb_start: f64,
    pub maneuver_start: f64,
    pub maneuver_end: f64,
    pub dr1_end: f64,
    pub dr2_end: f64,
}

/// The whole schedule, aligned to control ticks.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    pub maneuvers: Vec<ManeuverTimes>,
    pub end_s: f64,
}

impl Schedule {
    pub fn new(r: &ResolvedConfig, plan: &ManeuverPlan) -> Schedule {
        let tc = r.control_div as f64 * r.config.plant.physics_dt_s;
        let snap = |t: f64| (t / tc - 1e-9).ceil().max(0.0) * tc;
        let f = &r.config.flight;
        let mut t = snap(f.hover_s);
        let mut maneuvers = Vec::with_capacity(f.consecutive as usize);
        for _ in 0..f.consecutive {
            let climb_start = t;
            let maneuver_start = snap(climb_start + f.climb_s);
            let maneuver_end = snap(maneuver_start + plan.duration_s);
            let dr1_end = snap(maneuver_end + f.dr1_s);
            let dr2_end = snap(dr1_end + f.settle_s);
            maneuvers.push(ManeuverTimes {
                climb_start,
                maneuver_start,
                maneuver_end,
                dr1_end,
                dr2_end,
            });
            t = dr2_end;
        }
        Schedule {
            maneuvers,
            end_s: t,
        }
    }

    /// Phase and maneuver index at time `t` (evaluated on control ticks).
    pub fn phase_at(&self, t: f64) -> (Phase, usize) {
        let eps = 1e-9;
        for (i, m) in self.maneuvers.iter().enumerate() {
            if t + eps < m.climb_start {
                return (
                    if i == 0 { Phase::Hover } else { Phase::Dr2 },
                    i.saturating_sub(1),
                );
            }
            if t + eps < m.maneuver_start {
                return (Phase::Climb, i);
            }
            if t + eps < m.maneuver_end {
                return (Phase::Maneuver, i);
            }
            if t + eps < m.dr1_end {
                return (Phase::Dr1, i);
            }
            if t + eps < m.dr2_end {
                return (Phase::Dr2, i);
            }
        }
        (Phase::Dr2, self.maneuvers.len().saturating_sub(1))
    }
}
