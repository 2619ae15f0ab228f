//! CPU time next to wall time, for the tools' figures: on a machine shared
//! with other work the CPU time a measurement spends is steadier than its
//! wall time (Linux `/proc`; elsewhere the CPU figures are NaN).

use std::time::Instant;

/// Whose CPU time a [`Stopwatch`] counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Clock {
    /// The whole process, all threads (worker pools and llvmpipe's
    /// rasteriser threads included): `utime + stime` of `/proc/self/stat`,
    /// in clock ticks of 10 ms.
    Process,
    /// The calling thread only: the run time of `/proc/thread-self/schedstat`,
    /// in ns.
    Thread,
}

/// Clock ticks per second of `/proc/self/stat` (`USER_HZ`, 100 on Linux).
const TICKS_PER_S: f64 = 100.0;

impl Clock {
    /// CPU time consumed so far, s; `None` where `/proc` cannot be read.
    pub fn now_s(self) -> Option<f64> {
        match self {
            Clock::Process => {
                let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
                process_ticks(&stat).map(|t| t / TICKS_PER_S)
            }
            Clock::Thread => {
                let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
                let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
                Some(ns * 1e-9)
            }
        }
    }
}

/// `utime + stime` in ticks from the text of `/proc/<pid>/stat`. The command
/// name (field 2, in parentheses) may hold spaces, so the fields are counted
/// after its closing `)`: fields 14 and 15 are the 12th and 13th there.
fn process_ticks(stat: &str) -> Option<f64> {
    let (_, after) = stat.rsplit_once(')')?;
    let mut f = after.split_whitespace().skip(11);
    let utime: f64 = f.next()?.parse().ok()?;
    let stime: f64 = f.next()?.parse().ok()?;
    Some(utime + stime)
}

/// Wall and CPU time since [`Stopwatch::start`].
#[derive(Clone, Copy, Debug)]
pub struct Stopwatch {
    clock: Clock,
    wall: Instant,
    cpu_s: Option<f64>,
}

/// What a [`Stopwatch`] measured, s; `cpu_s` is NaN where `/proc` was unreadable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Elapsed {
    pub wall_s: f64,
    pub cpu_s: f64,
}

impl Elapsed {
    /// Both times per one of `n` repetitions.
    pub fn per_call(self, n: usize) -> Elapsed {
        let n = n.max(1) as f64;
        Elapsed {
            wall_s: self.wall_s / n,
            cpu_s: self.cpu_s / n,
        }
    }
}

impl Stopwatch {
    pub fn start(clock: Clock) -> Stopwatch {
        Stopwatch {
            clock,
            cpu_s: clock.now_s(),
            wall: Instant::now(),
        }
    }

    pub fn elapsed(&self) -> Elapsed {
        let wall_s = self.wall.elapsed().as_secs_f64();
        let cpu_s = match (self.cpu_s, self.clock.now_s()) {
            (Some(a), Some(b)) => b - a,
            _ => f64::NAN,
        };
        Elapsed { wall_s, cpu_s }
    }
}

/// Runs `f` `n` times; the wall and CPU time of one call.
pub fn time_per_call<T>(clock: Clock, n: usize, mut f: impl FnMut() -> T) -> Elapsed {
    let sw = Stopwatch::start(clock);
    for _ in 0..n {
        std::hint::black_box(f());
    }
    sw.elapsed().per_call(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_counted_after_the_command_name() {
        // A command name with spaces and a ')' of its own, then fields 3..=15
        // with utime = 7 and stime = 5.
        let stat = "42 (a b) c) S 1 2 3 4 5 6 7 8 9 10 7 5 0 0";
        assert_eq!(process_ticks(stat), Some(12.0));
        assert_eq!(process_ticks("42 (x) S 1"), None);
        assert_eq!(process_ticks("no name"), None);
    }

    #[test]
    fn busy_work_shows_on_the_thread_clock() {
        let Some(_) = Clock::Thread.now_s() else {
            return; // no /proc here
        };
        let sw = Stopwatch::start(Clock::Thread);
        let mut x = 0u64;
        while sw.elapsed().wall_s < 0.05 {
            x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
        }
        let e = sw.elapsed();
        assert!(e.cpu_s > 0.0 && e.cpu_s <= e.wall_s * 1.5, "{e:?}");
    }
}
