//! Aerobat headless renderer (wgpu): snapshots, thumbnails, time-lapse composites.
//!
//! Draws a [`aerobat_sim::Run`] offscreen — ground grid with scale numbers,
//! the trajectory as a tube coloured by time, |e_ω| or phase (with a legend),
//! an X-quadrotor at the chosen times with per-rotor thrust arrows and body
//! axes — and returns 8-bit sRGB RGBA pixels or PNG bytes; also draws
//! figures for papers (a heat map over two parameters, [`HeatmapFigure`]). Runs on a GPU or
//! on Mesa's software Vulkan (lavapipe) / GL (llvmpipe); `WGPU_BACKEND`
//! (`vulkan`, `gl`) picks the API. Frames: N is the inertial frame (n3 up),
//! metres; attitude `q_world_from_body` scalar-first. See `docs/render.md`.
//!
//! ```no_run
//! use aerobat_render::{CameraPreset, FrameRequest, Renderer, RenderOptions};
//! # fn demo(run: &aerobat_sim::Run) -> Result<(), aerobat_render::RenderError> {
//! let renderer = Renderer::new(RenderOptions::default())?;
//! let png = renderer.render_frame(run, &FrameRequest::thumbnail(CameraPreset::Oblique))?.to_png()?;
//! # let _ = png; Ok(()) }
//! ```

mod adapter;
mod camera;
mod color;
mod error;
mod figure;
mod font;
mod frame;
mod image;
mod math;
mod mesh;
mod passes;
mod pipelines;
mod renderer;
mod request;
mod scene;
mod targets;
mod tiles;

pub use self::adapter::{AdapterSummary, BackendChoice, RenderOptions};
pub use self::error::{RenderError, RenderResult};
pub use self::figure::{FigureAxis, HEATMAP_CELLS_RANGE, HeatmapFigure, HeatmapLayout};
pub use self::image::{ImageDiff, RgbaImage};
pub use self::renderer::{FrameTimings, Renderer};
pub use self::request::{
    CameraPreset, CameraSpec, ColorBy, DEFAULT_VFOV_DEG, ExplicitCamera, FrameRequest, ImageSize,
    Layers, MAX_SIZE, MIN_SIZE, POSES_RANGE, TimelapseRequest, VEHICLE_SCALE_RANGE,
};
pub use self::scene::ROTOR_POSITIONS_BODY_M;
