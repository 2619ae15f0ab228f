//! Which rates tick at a physics step: the control loop and the telemetry
//! run every `control_div` and `telemetry_div` steps, from step 0.

/// Steps to the next control / telemetry tick (counters, not `%`: a 64-bit
/// division per step costs more than the rest of the loop's bookkeeping).
#[derive(Debug, Clone, Copy)]
pub(super) struct Ticks {
    control_div: u64,
    telemetry_div: u64,
    to_control: u64,
    to_telemetry: u64,
}

impl Ticks {
    pub(super) fn new(control_div: u64, telemetry_div: u64) -> Ticks {
        Ticks {
            control_div,
            telemetry_div,
            to_control: 0,
            to_telemetry: 0,
        }
    }

    /// Whether the control loop and the telemetry tick at this step; call
    /// once per step.
    #[inline(always)]
    pub(super) fn next(&mut self) -> (bool, bool) {
        let control_tick = self.to_control == 0;
        let telemetry_tick = self.to_telemetry == 0;
        self.to_control = if control_tick {
            self.control_div
        } else {
            self.to_control
        } - 1;
        self.to_telemetry = if telemetry_tick {
            self.telemetry_div
        } else {
            self.to_telemetry
        } - 1;
        (control_tick, telemetry_tick)
    }
}
