//! Limits on load: the bounded pool of simulation threads (runs in flight in
//! total and per client), the WebSocket rate limiter and the per-client
//! connection count. Exceeding one gives a 429 with `Retry-After`, never a
//! hang: a run is admitted or refused at once, then waits at most for a free
//! thread of the pool.

use std::collections::HashMap;
use std::net::IpAddr;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use tokio::sync::Semaphore;

use super::error::ApiError;

/// Every limit of the server, with its default.
#[derive(Debug, Clone)]
pub struct Limits {
    /// Largest request body, bytes (1 MiB).
    pub body_bytes: usize,
    /// Simulations running at once on blocking threads (default: the CPU count).
    pub runs_running: usize,
    /// Runs admitted at once, running or waiting for a thread (default 64).
    pub runs_in_flight: usize,
    /// Runs admitted at once for one client address over HTTP (default 4).
    pub runs_per_client: usize,
    /// Most telemetry samples in one `POST /api/simulate` response (200 000).
    pub telemetry_samples: usize,
    /// Largest WebSocket message accepted, bytes (256 KiB).
    pub ws_message_bytes: usize,
    /// WebSocket messages accepted per second and connection (60).
    pub ws_messages_per_s: u32,
    /// Open WebSocket connections per client address (64).
    pub ws_connections_per_client: usize,
    /// Largest `max_points` of a compact run (20 000).
    pub max_points: usize,
    /// Most certificate SDPs one region map may solve (40 000, about 20
    /// CPU-seconds: a 100 × 100 map at one γ, or 55 × 55 at each node's best).
    pub region_sdps: usize,
}

impl Default for Limits {
    fn default() -> Self {
        let cpus = std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(2);
        Limits {
            body_bytes: 1024 * 1024,
            runs_running: cpus,
            runs_in_flight: 64,
            runs_per_client: 4,
            telemetry_samples: 200_000,
            ws_message_bytes: 256 * 1024,
            ws_messages_per_s: 60,
            ws_connections_per_client: 64,
            max_points: 20_000,
            region_sdps: 40_000,
        }
    }
}

/// The bounded pool of simulation threads.
#[derive(Debug, Clone)]
pub struct RunPool {
    inner: Arc<PoolInner>,
}

#[derive(Debug)]
struct PoolInner {
    threads: Arc<Semaphore>,
    in_flight: AtomicUsize,
    max_in_flight: usize,
    per_client: Mutex<HashMap<IpAddr, usize>>,
    max_per_client: usize,
}

/// An admitted run; releases its place when dropped.
#[derive(Debug)]
pub struct RunTicket {
    pool: Arc<PoolInner>,
    client: Option<IpAddr>,
}

impl Drop for RunTicket {
    fn drop(&mut self) {
        self.pool.in_flight.fetch_sub(1, Ordering::SeqCst);
        if let Some(ip) = self.client
            && let Ok(mut m) = self.pool.per_client.lock()
            && let Some(n) = m.get_mut(&ip)
        {
            *n -= 1;
            if *n == 0 {
                m.remove(&ip);
            }
        }
    }
}

impl RunPool {
    pub fn new(limits: &Limits) -> RunPool {
        RunPool {
            inner: Arc::new(PoolInner {
                threads: Arc::new(Semaphore::new(limits.runs_running.max(1))),
                in_flight: AtomicUsize::new(0),
                max_in_flight: limits.runs_in_flight.max(1),
                per_client: Mutex::new(HashMap::new()),
                max_per_client: limits.runs_per_client.max(1),
            }),
        }
    }

    /// Runs admitted now (running or waiting).
    pub fn in_flight(&self) -> usize {
        self.inner.in_flight.load(Ordering::SeqCst)
    }

    /// Admits a run or refuses it with a 429. `client` is counted against
    /// the per-client limit when given.
    pub fn admit(&self, client: Option<IpAddr>) -> Result<RunTicket, ApiError> {
        let p = &self.inner;
        let prev = p.in_flight.fetch_add(1, Ordering::SeqCst);
        if prev >= p.max_in_flight {
            p.in_flight.fetch_sub(1, Ordering::SeqCst);
            return Err(ApiError::TooMany {
                message: format!(
                    "too many runs in flight on this server (at most {})",
                    p.max_in_flight
                ),
                retry_after_s: 1,
            });
        }
        if let Some(ip) = client {
            let mut m = p.per_client.lock().map_err(|_| {
                p.in_flight.fetch_sub(1, Ordering::SeqCst);
                ApiError::internal(anyhow::anyhow!("run pool lock poisoned"))
            })?;
            let n = m.entry(ip).or_insert(0);
            if *n >= p.max_per_client {
                p.in_flight.fetch_sub(1, Ordering::SeqCst);
                return Err(ApiError::TooMany {
                    message: format!(
                        "too many runs in flight for this client (at most {})",
                        p.max_per_client
                    ),
                    retry_after_s: 1,
                });
            }
            *n += 1;
        }
        Ok(RunTicket {
            pool: self.inner.clone(),
            client,
        })
    }

    /// Waits for a free thread and runs `f` on it (`spawn_blocking`). The
    /// thread and the ticket stay taken until `f` returns, even when the
    /// caller stops waiting.
    pub async fn run<T, F>(&self, ticket: RunTicket, f: F) -> Result<T, ApiError>
    where
        T: Send + 'static,
        F: FnOnce() -> T + Send + 'static,
    {
        let permit = self
            .inner
            .threads
            .clone()
            .acquire_owned()
            .await
            .map_err(ApiError::internal)?;
        tokio::task::spawn_blocking(move || {
            let _held = (permit, ticket);
            f()
        })
        .await
        .map_err(ApiError::internal)
    }

    /// Waits for a free thread, then calls `ready` (which may decide to
    /// skip the run) before running `f` on it.
    pub async fn run_if<T, F, R>(
        &self,
        ticket: RunTicket,
        ready: R,
        f: F,
    ) -> Result<Option<T>, ApiError>
    where
        T: Send + 'static,
        F: FnOnce() -> T + Send + 'static,
        R: FnOnce() -> bool,
    {
        let permit = self
            .inner
            .threads
            .clone()
            .acquire_owned()
            .await
            .map_err(ApiError::internal)?;
        if !ready() {
            return Ok(None);
        }
        tokio::task::spawn_blocking(move || {
            let _held = (permit, ticket);
            f()
        })
        .await
        .map(Some)
        .map_err(ApiError::internal)
    }
}

/// A token bucket: `rate` tokens per second, bursts up to `rate`.
#[derive(Debug)]
pub struct RateLimiter {
    rate: f64,
    tokens: f64,
    last: Instant,
}

impl RateLimiter {
    pub fn new(per_s: u32) -> RateLimiter {
        let rate = f64::from(per_s.max(1));
        RateLimiter {
            rate,
            tokens: rate,
            last: Instant::now(),
        }
    }

    /// Takes a token if there is one.
    pub fn allow(&mut self) -> bool {
        let now = Instant::now();
        let dt = now.duration_since(self.last).as_secs_f64();
        self.last = now;
        self.tokens = (self.tokens + dt * self.rate).min(self.rate);
        if self.tokens >= 1.0 {
            self.tokens -= 1.0;
            true
        } else {
            false
        }
    }
}

/// Counts open connections per client address.
#[derive(Debug, Clone, Default)]
pub struct ConnectionCounter {
    inner: Arc<Mutex<HashMap<IpAddr, usize>>>,
}

/// An open connection; released on drop.
#[derive(Debug)]
pub struct ConnectionGuard {
    inner: Arc<Mutex<HashMap<IpAddr, usize>>>,
    ip: Option<IpAddr>,
}

impl ConnectionCounter {
    /// Opens a connection for `ip` or refuses it (429) over `max`.
    pub fn open(&self, ip: Option<IpAddr>, max: usize) -> Result<ConnectionGuard, ApiError> {
        if let Some(ip) = ip {
            let mut m = self
                .inner
                .lock()
                .map_err(|_| ApiError::internal(anyhow::anyhow!("connection lock poisoned")))?;
            let n = m.entry(ip).or_insert(0);
            if *n >= max {
                return Err(ApiError::TooMany {
                    message: format!("too many live connections from this client (at most {max})"),
                    retry_after_s: 1,
                });
            }
            *n += 1;
        }
        Ok(ConnectionGuard {
            inner: self.inner.clone(),
            ip,
        })
    }
}

impl Drop for ConnectionGuard {
    fn drop(&mut self) {
        if let Some(ip) = self.ip
            && let Ok(mut m) = self.inner.lock()
            && let Some(n) = m.get_mut(&ip)
        {
            *n -= 1;
            if *n == 0 {
                m.remove(&ip);
            }
        }
    }
}
