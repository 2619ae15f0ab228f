//! The flight phase the run is in and the spans it has flown (MODEL.md
//! §2.4), switched on control ticks by the [`Schedule`].

use crate::maneuver::{Phase, Schedule};
use crate::simulation::PhaseSpan;

/// The current phase and maneuver, and the finished spans.
#[derive(Debug, Clone)]
pub(super) struct PhaseLog {
    pub(super) phase: Phase,
    /// Index of the current maneuver.
    pub(super) idx: usize,
    span_start: f64,
    spans: Vec<PhaseSpan>,
}

impl PhaseLog {
    /// Hover at t = 0, with room for every span of `schedule`.
    pub(super) fn new(schedule: &Schedule) -> PhaseLog {
        PhaseLog {
            phase: Phase::Hover,
            idx: 0,
            span_start: 0.0,
            spans: Vec::with_capacity(schedule.maneuvers.len() * 4 + 1),
        }
    }

    /// Moves to the schedule's phase at `t`: closes the current span and
    /// returns the new phase when it changed.
    pub(super) fn advance(&mut self, schedule: &Schedule, t: f64) -> Option<Phase> {
        let (new_phase, new_idx) = schedule.phase_at(t);
        if new_phase == self.phase && new_idx == self.idx {
            return None;
        }
        self.spans.push(PhaseSpan {
            phase: self.phase,
            maneuver_index: self.idx as u32,
            start_s: self.span_start,
            end_s: t,
        });
        self.span_start = t;
        self.phase = new_phase;
        self.idx = new_idx;
        Some(new_phase)
    }

    /// Closes the last span at `t_end` and returns them all.
    pub(super) fn finish(mut self, t_end: f64) -> Vec<PhaseSpan> {
        self.spans.push(PhaseSpan {
            phase: self.phase,
            maneuver_index: self.idx as u32,
            start_s: self.span_start,
            end_s: t_end,
        });
        self.spans
    }
}
