//! The render service behind `GET /api/presets/{id}/thumbnail.png` and
//! `POST /api/render`: one long-lived [`Renderer`] on its own thread (it owns
//! the wgpu device), fed through a bounded queue, and an in-memory LRU cache
//! of PNGs keyed by a content hash with a byte limit.
//!
//! Nothing here blocks the async runtime: jobs are queued with `try_send`
//! (a full queue is refused at once) and answered through a oneshot
//! channel. The renderer is created on the worker thread the first time it
//! is needed (or at start-up by `aerobat serve`); when no adapter exists the
//! worker keeps answering every job with that error (HTTP 503 naming the
//! driver packages) and the rest of the server is unaffected.

use std::collections::{BTreeMap, HashMap};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};
use std::sync::{Arc, Mutex, OnceLock};
use std::thread::JoinHandle;

use aerobat_render::{RenderError, RenderOptions, Renderer};
use axum::body::Bytes;

use super::error::ApiError;

/// Creates the renderer (on the worker thread).
pub type RendererFactory = Box<dyn FnOnce() -> Result<Renderer, RenderError> + Send>;

/// A job for the worker: gets the renderer, or the message saying why there is none.
type Job = Box<dyn FnOnce(Result<&Renderer, &str>) + Send>;

/// Sizes of the queue and the cache.
#[derive(Debug, Clone, Copy)]
pub struct RenderLimits {
    /// Jobs waiting for the render thread (default 16); more → 503.
    pub queue: usize,
    /// Bytes of PNG kept in the cache (default 64 MiB).
    pub cache_bytes: usize,
}

impl Default for RenderLimits {
    fn default() -> Self {
        RenderLimits {
            queue: 16,
            cache_bytes: 64 * 1024 * 1024,
        }
    }
}

/// What the worker found when it created the renderer.
#[derive(Debug, Clone)]
pub enum RendererStatus {
    /// Not created yet (no request needed it so far), or being created.
    Starting,
    /// Backend and adapter in use.
    Ready { backend: String, adapter: String },
    /// No renderer: the message names the missing driver packages.
    Unavailable(String),
}

/// The render worker and the PNG cache (cheap to clone).
#[derive(Clone)]
pub struct RenderService {
    inner: Arc<Inner>,
}

struct Inner {
    limits: RenderLimits,
    factory: Mutex<Option<RendererFactory>>,
    sender: OnceLock<SyncSender<Job>>,
    status: Arc<Mutex<RendererStatus>>,
    cache: Mutex<PngCache>,
    /// Set by [`RenderService::shutdown`]: the worker ends after its job.
    stop: Arc<AtomicBool>,
    thread: Mutex<Option<JoinHandle<()>>>,
}

impl Drop for Inner {
    /// The last handle is gone (a test's app state, a server that never
    /// called [`RenderService::shutdown`]): stop the worker and wait until it
    /// has dropped its renderer. Otherwise the driver is torn down on the
    /// worker thread while the process exits on another, and lavapipe's exit
    /// handlers crash (a segfault after every test had passed, seen in about
    /// 1 of 30 runs of `api_render` on the loaded 2-core machine).
    fn drop(&mut self) {
        if let Some(h) = self.stop_worker()
            && h.thread().id() != std::thread::current().id()
        {
            let _ = h.join();
        }
    }
}

impl Inner {
    /// Tells the worker to end after its current job and hands over its
    /// thread to wait on (`None` when it never started or was stopped).
    fn stop_worker(&self) -> Option<JoinHandle<()>> {
        let tx = self.sender.get()?;
        self.stop.store(true, Ordering::Relaxed);
        // Wakes a waiting worker; a full queue wakes it anyway.
        let _ = tx.try_send(Box::new(|_| {}));
        match self.thread.lock() {
            Ok(mut t) => t.take(),
            Err(poisoned) => poisoned.into_inner().take(),
        }
    }
}

impl std::fmt::Debug for RenderService {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RenderService")
            .field("limits", &self.inner.limits)
            .field("status", &self.status())
            .finish_non_exhaustive()
    }
}

impl Default for RenderService {
    fn default() -> Self {
        RenderService::new(RenderLimits::default())
    }
}

impl RenderService {
    /// A service over `Renderer::new(RenderOptions::default())` (adapter
    /// from `WGPU_BACKEND`, 4× MSAA), created on first use.
    pub fn new(limits: RenderLimits) -> RenderService {
        RenderService::with_factory(limits, Box::new(|| Renderer::new(RenderOptions::default())))
    }

    /// A service whose renderer comes from `factory` (tests inject a
    /// failing one to check the 503 path).
    pub fn with_factory(limits: RenderLimits, factory: RendererFactory) -> RenderService {
        RenderService {
            inner: Arc::new(Inner {
                limits: RenderLimits {
                    queue: limits.queue.max(1),
                    cache_bytes: limits.cache_bytes,
                },
                factory: Mutex::new(Some(factory)),
                sender: OnceLock::new(),
                status: Arc::new(Mutex::new(RendererStatus::Starting)),
                cache: Mutex::new(PngCache::new(limits.cache_bytes)),
                stop: Arc::new(AtomicBool::new(false)),
                thread: Mutex::new(None),
            }),
        }
    }

    /// The renderer's state.
    pub fn status(&self) -> RendererStatus {
        self.inner
            .status
            .lock()
            .map(|s| s.clone())
            .unwrap_or(RendererStatus::Unavailable(
                "render status lock poisoned".into(),
            ))
    }

    /// Starts the worker thread (once); it creates the renderer.
    pub fn start(&self) {
        let _ = self.sender();
    }

    /// Stops the render thread and waits (at most `limit`) until it has
    /// dropped its renderer. The process must not exit with the driver still
    /// live on another thread: Mesa's LLVM racing the exit handlers hangs or
    /// crashes the process instead of exiting.
    pub async fn shutdown(&self, limit: std::time::Duration) {
        if let Some(h) = self.inner.stop_worker() {
            let join = tokio::task::spawn_blocking(move || h.join());
            if tokio::time::timeout(limit, join).await.is_err() {
                tracing::warn!("the render thread did not stop in {limit:?}");
            }
        }
    }

    fn sender(&self) -> &SyncSender<Job> {
        self.inner.sender.get_or_init(|| {
            let (tx, rx) = sync_channel::<Job>(self.inner.limits.queue);
            let factory = self.inner.factory.lock().ok().and_then(|mut f| f.take());
            let status = Arc::clone(&self.inner.status);
            let stop = Arc::clone(&self.inner.stop);
            let spawned = std::thread::Builder::new()
                .name("aerobat-render".into())
                .spawn(move || worker(factory, rx, status, stop));
            match spawned {
                Ok(h) => {
                    if let Ok(mut t) = self.inner.thread.lock() {
                        *t = Some(h);
                    }
                }
                Err(e) => {
                    if let Ok(mut s) = self.inner.status.lock() {
                        *s = RendererStatus::Unavailable(format!(
                            "could not start the render thread: {e}"
                        ));
                    }
                }
            }
            tx
        })
    }

    /// 503 when it is known that there is no renderer.
    pub fn check_available(&self) -> Result<(), ApiError> {
        match self.status() {
            RendererStatus::Unavailable(m) => Err(ApiError::Unavailable(m)),
            _ => Ok(()),
        }
    }

    /// Runs `f` on the render thread and waits (asynchronously) for its
    /// result. A full queue is refused at once with a 503.
    pub async fn run<T, F>(&self, f: F) -> Result<T, ApiError>
    where
        T: Send + 'static,
        F: FnOnce(&Renderer) -> Result<T, ApiError> + Send + 'static,
    {
        let (tx, rx) = tokio::sync::oneshot::channel();
        let job: Job = Box::new(move |r| {
            let out = match r {
                Ok(renderer) => f(renderer),
                Err(m) => Err(ApiError::Unavailable(m.to_string())),
            };
            let _ = tx.send(out);
        });
        match self.sender().try_send(job) {
            Ok(()) => {}
            Err(TrySendError::Full(_)) => {
                return Err(ApiError::Unavailable(format!(
                    "the renderer is busy ({} renders waiting): try again shortly",
                    self.inner.limits.queue
                )));
            }
            Err(TrySendError::Disconnected(_)) => {
                return Err(ApiError::Unavailable(match self.status() {
                    RendererStatus::Unavailable(m) => m,
                    _ => "the render thread has stopped".into(),
                }));
            }
        }
        rx.await
            .map_err(|_| ApiError::Unavailable("the render thread dropped the job".into()))?
    }

    /// A cached PNG.
    pub fn cached(&self, key: &str) -> Option<Bytes> {
        self.inner.cache.lock().ok()?.get(key)
    }

    /// Keeps a PNG (evicting the least recently used beyond the byte limit).
    pub fn store(&self, key: String, png: Bytes) {
        if let Ok(mut c) = self.inner.cache.lock() {
            c.insert(key, png);
        }
    }

    /// (entries, bytes) in the cache.
    pub fn cache_usage(&self) -> (usize, usize) {
        self.inner
            .cache
            .lock()
            .map(|c| (c.entries.len(), c.bytes))
            .unwrap_or((0, 0))
    }
}

fn worker(
    factory: Option<RendererFactory>,
    rx: Receiver<Job>,
    status: Arc<Mutex<RendererStatus>>,
    stop: Arc<AtomicBool>,
) {
    let made = match factory {
        Some(f) => f().map_err(|e| e.to_string()),
        None => Err("the renderer factory was already used".to_string()),
    };
    let new_status = match &made {
        Ok(r) => {
            let a = r.adapter();
            tracing::info!(backend = %a.backend, adapter = %a.name, msaa = a.msaa_samples, "renderer ready");
            RendererStatus::Ready {
                backend: a.backend.clone(),
                adapter: a.name.clone(),
            }
        }
        Err(m) => {
            tracing::warn!(error = %m, "no renderer: thumbnails and /api/render answer 503");
            RendererStatus::Unavailable(m.clone())
        }
    };
    if let Ok(mut s) = status.lock() {
        *s = new_status;
    }
    while let Ok(job) = rx.recv() {
        if stop.load(Ordering::Relaxed) {
            // Jobs still queued get "unavailable" (their senders see the
            // channel close); the renderer drops here, on its own thread.
            break;
        }
        match &made {
            Ok(r) => job(Ok(r)),
            Err(m) => job(Err(m)),
        }
    }
}

/// An LRU map of PNGs with a limit on their total bytes.
struct PngCache {
    limit: usize,
    bytes: usize,
    tick: u64,
    entries: HashMap<String, (Bytes, u64)>,
    by_use: BTreeMap<u64, String>,
}

impl PngCache {
    fn new(limit: usize) -> PngCache {
        PngCache {
            limit,
            bytes: 0,
            tick: 0,
            entries: HashMap::new(),
            by_use: BTreeMap::new(),
        }
    }

    fn get(&mut self, key: &str) -> Option<Bytes> {
        self.tick += 1;
        let tick = self.tick;
        let (png, used) = self.entries.get_mut(key)?;
        self.by_use.remove(used);
        *used = tick;
        self.by_use.insert(tick, key.to_string());
        Some(png.clone())
    }

    fn insert(&mut self, key: String, png: Bytes) {
        if png.len() > self.limit {
            return;
        }
        if let Some((old, used)) = self.entries.remove(&key) {
            self.bytes -= old.len();
            self.by_use.remove(&used);
        }
        while self.bytes + png.len() > self.limit {
            let Some((_, oldest)) = self.by_use.pop_first() else {
                break;
            };
            if let Some((old, _)) = self.entries.remove(&oldest) {
                self.bytes -= old.len();
            }
        }
        self.tick += 1;
        self.bytes += png.len();
        self.by_use.insert(self.tick, key.clone());
        self.entries.insert(key, (png, self.tick));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cache_evicts_least_recently_used_beyond_the_byte_limit() {
        let mut c = PngCache::new(10);
        c.insert("a".into(), Bytes::from(vec![0; 4]));
        c.insert("b".into(), Bytes::from(vec![0; 4]));
        assert!(c.get("a").is_some()); // a is now newer than b
        c.insert("c".into(), Bytes::from(vec![0; 4]));
        assert!(c.get("b").is_none(), "b was the least recently used");
        assert!(c.get("a").is_some() && c.get("c").is_some());
        assert_eq!(c.bytes, 8);
        c.insert("big".into(), Bytes::from(vec![0; 11]));
        assert!(c.get("big").is_none(), "larger than the whole cache");
        c.insert("a".into(), Bytes::from(vec![0; 2]));
        assert_eq!(c.bytes, 6);
        assert_eq!(c.entries.len(), c.by_use.len());
    }

    #[tokio::test]
    async fn a_failing_factory_gives_503_with_its_message() {
        let s = RenderService::with_factory(
            RenderLimits::default(),
            Box::new(|| {
                Err(RenderError::NoAdapter {
                    backends: "vulkan".into(),
                    hint: "install `libvulkan1 mesa-vulkan-drivers`".into(),
                })
            }),
        );
        let e = s.run(|_| Ok(())).await.unwrap_err();
        assert_eq!(e.status(), 503);
        assert!(e.to_string().contains("mesa-vulkan-drivers"), "{e}");
        assert!(matches!(s.status(), RendererStatus::Unavailable(_)));
        assert!(s.check_available().is_err());
    }
}
