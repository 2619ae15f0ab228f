//! Adapter choice and device creation: which backend, how many samples,
//! whether the MSAA mesh layer is resolved by the shader, and what the
//! renderer runs on.

use std::sync::{Arc, Mutex};

use crate::error::{RenderError, RenderResult};
use crate::targets::{COLOR_FORMAT, DEPTH_FORMAT, MESH_LAYER_FORMAT};

/// Which graphics API to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BackendChoice {
    /// `WGPU_BACKEND` if set (`vulkan`, `gl`, …), else Vulkan then GL.
    #[default]
    FromEnv,
    Vulkan,
    Gl,
}

/// How to set up the renderer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RenderOptions {
    pub backend: BackendChoice,
    /// Samples per pixel wanted (1 or 4); 4 falls back to 1 where the adapter
    /// cannot multisample the colour and depth formats.
    pub msaa_samples: u32,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            backend: BackendChoice::FromEnv,
            msaa_samples: 4,
        }
    }
}

/// What the renderer runs on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AdapterSummary {
    /// `"vulkan"` or `"gl"`.
    pub backend: String,
    /// Adapter name, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub name: String,
    pub driver: String,
    /// `"cpu"`, `"discrete_gpu"`, …
    pub device_type: String,
    /// MSAA samples in use (1 or 4).
    pub msaa_samples: u32,
}

/// The Debian packages providing a software driver for `backends`.
fn driver_hint(backends: wgpu::Backends) -> String {
    let mut parts = Vec::new();
    if backends.contains(wgpu::Backends::VULKAN) {
        parts.push("for Vulkan (lavapipe) install `libvulkan1 mesa-vulkan-drivers`");
    }
    if backends.contains(wgpu::Backends::GL) {
        parts.push("for GL (llvmpipe) install `libegl1 libegl-mesa0 libgl1-mesa-dri`");
    }
    if parts.is_empty() {
        return "WGPU_BACKEND selects no backend this build supports: use `vulkan` or `gl`".into();
    }
    format!(
        "{} (apt-get install -y …; a GPU driver works too; set XDG_RUNTIME_DIR)",
        parts.join("; ")
    )
}

/// `"vulkan, gl"` for the requested backends.
fn backends_list(backends: wgpu::Backends) -> String {
    let names: Vec<&str> = [
        (wgpu::Backends::VULKAN, "vulkan"),
        (wgpu::Backends::GL, "gl"),
        (wgpu::Backends::METAL, "metal"),
        (wgpu::Backends::DX12, "dx12"),
        (wgpu::Backends::BROWSER_WEBGPU, "webgpu"),
    ]
    .into_iter()
    .filter(|(b, _)| backends.contains(*b))
    .map(|(_, n)| n)
    .collect();
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

fn backend_name(b: wgpu::Backend) -> String {
    match b {
        wgpu::Backend::Vulkan => "vulkan".into(),
        wgpu::Backend::Gl => "gl".into(),
        other => format!("{other:?}").to_lowercase(),
    }
}

/// The device, its queue and the choices made for it.
pub(crate) struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub summary: AdapterSummary,
    /// MSAA through the single-sampled ground and the tile shader resolve
    /// (Vulkan); otherwise everything multisampled and resolved by the driver.
    pub shader_resolve: bool,
    /// Format of the multisampled colour target (see [`MESH_LAYER_FORMAT`]).
    pub layer_format: wgpu::TextureFormat,
    /// The first error no error scope caught (reported by the next frame).
    pub uncaptured: Arc<Mutex<Option<String>>>,
}

impl Gpu {
    /// Finds an adapter (respecting `WGPU_BACKEND` unless `options.backend`
    /// names one) and creates the device.
    ///
    /// # Errors
    /// [`RenderError::BadField`] for `msaa_samples` other than 1 or 4;
    /// [`RenderError::NoAdapter`] with the Debian packages to install when no
    /// adapter exists; [`RenderError::Device`] when the device cannot be created.
    pub fn open(options: RenderOptions) -> RenderResult<Gpu> {
        if options.msaa_samples != 1 && options.msaa_samples != 4 {
            return Err(RenderError::bad_field(
                "msaa_samples",
                options.msaa_samples,
                "1 or 4",
            ));
        }
        let backends = match options.backend {
            BackendChoice::FromEnv => {
                wgpu::Backends::from_env().unwrap_or(wgpu::Backends::VULKAN | wgpu::Backends::GL)
            }
            BackendChoice::Vulkan => wgpu::Backends::VULKAN,
            BackendChoice::Gl => wgpu::Backends::GL,
        };
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = backends;
        desc.flags = wgpu::InstanceFlags::default().with_env();
        desc.backend_options = wgpu::BackendOptions::from_env_or_default();
        let instance = wgpu::Instance::new(desc);
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            ..Default::default()
        }))
        .map_err(|e| RenderError::NoAdapter {
            backends: backends_list(backends),
            hint: format!("{}; wgpu said: {e}", driver_hint(backends)),
        })?;
        let info = adapter.get_info();
        let supports = |f: wgpu::TextureFormat, n: u32| {
            adapter
                .get_texture_format_features(f)
                .flags
                .sample_count_supported(n)
        };
        let samples = if options.msaa_samples == 4
            && supports(COLOR_FORMAT, 4)
            && supports(DEPTH_FORMAT, 4)
        {
            4
        } else {
            1
        };
        // On GL (llvmpipe) the shader resolve read back an empty mesh
        // layer; GL keeps the driver resolve.
        let shader_resolve = samples > 1 && info.backend == wgpu::Backend::Vulkan;
        let layer_format = if shader_resolve && supports(MESH_LAYER_FORMAT, samples) {
            MESH_LAYER_FORMAT
        } else {
            COLOR_FORMAT
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("aerobat-render"),
            required_features: wgpu::Features::empty(),
            required_limits: adapter.limits(),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device {
            adapter: info.name.clone(),
            message: e.to_string(),
        })?;
        let uncaptured: Arc<Mutex<Option<String>>> = Arc::new(Mutex::new(None));
        {
            let slot = Arc::clone(&uncaptured);
            device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
                if let Ok(mut s) = slot.lock() {
                    s.get_or_insert_with(|| e.to_string());
                }
            }));
        }
        let summary = AdapterSummary {
            backend: backend_name(info.backend),
            name: info.name.clone(),
            driver: format!("{} {}", info.driver, info.driver_info)
                .trim()
                .to_owned(),
            device_type: format!("{:?}", info.device_type).to_lowercase(),
            msaa_samples: samples,
        };
        Ok(Gpu {
            device,
            queue,
            summary,
            shader_resolve,
            layer_format,
            uncaptured,
        })
    }
}
