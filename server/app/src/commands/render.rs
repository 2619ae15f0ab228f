//! `aerobat render run.json --out fig.png [--timelapse N] [--camera ...] [--size WxH]`:
//! a PNG of a simulated run (single frame or Fig. 2.8-style time-lapse),
//! drawn offscreen by `aerobat-render`.

use std::path::PathBuf;

use aerobat_render::{
    CameraPreset, ColorBy, FrameRequest, ImageSize, RenderError, RenderOptions, Renderer,
    TimelapseRequest,
};
use aerobat_sim::Run;

use super::CliError;

#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// A run written by `aerobat simulate --out run.json`.
    pub run: PathBuf,
    /// Output PNG file.
    #[arg(long)]
    pub out: PathBuf,
    /// Draw N evenly spaced poses (a time-lapse composite) instead of one frame.
    #[arg(long)]
    pub timelapse: Option<u32>,
    /// Camera preset: side, oblique, top or follow.
    #[arg(long, default_value = "oblique")]
    pub camera: String,
    /// Image size, e.g. 1920x1080 (320x180 to 3840x2160).
    #[arg(long, default_value = "1280x720")]
    pub size: String,
    /// Trajectory colour: time, e_omega or phase.
    #[arg(long, default_value = "time")]
    pub color_by: String,
    /// Time of the single frame's vehicle pose, s (default: the last sample).
    #[arg(long)]
    pub t: Option<f64>,
}

fn input(field: &str, e: impl std::fmt::Display) -> CliError {
    CliError::Input(format!("{field}: {e}"))
}

impl From<RenderError> for CliError {
    fn from(e: RenderError) -> Self {
        match e {
            RenderError::BadField { .. } | RenderError::BadRun(..) => {
                CliError::Input(e.to_string())
            }
            other => CliError::Failure(other.to_string()),
        }
    }
}

pub fn run(a: &RenderArgs) -> Result<(), CliError> {
    let text =
        std::fs::read_to_string(&a.run).map_err(|e| input(&a.run.display().to_string(), e))?;
    let run: Run = serde_json::from_str(&text).map_err(|e| {
        input(
            &a.run.display().to_string(),
            format!("not a run written by `aerobat simulate --out run.json`: {e}"),
        )
    })?;
    let size: ImageSize = a.size.parse().map_err(|e| input("--size", e))?;
    let camera: CameraPreset = a.camera.parse().map_err(|e| input("--camera", e))?;
    let color_by: ColorBy = a.color_by.parse().map_err(|e| input("--color-by", e))?;
    let renderer = Renderer::new(RenderOptions::default())?;
    let image = match a.timelapse {
        Some(poses) => renderer.render_timelapse(
            &run,
            &TimelapseRequest {
                size,
                camera: camera.into(),
                color_by,
                poses,
                ..TimelapseRequest::default()
            },
        )?,
        None => renderer.render_frame(
            &run,
            &FrameRequest {
                size,
                camera: camera.into(),
                color_by,
                t_s: a.t,
                ..FrameRequest::default()
            },
        )?,
    };
    let png = image.to_png()?;
    std::fs::write(&a.out, png)
        .map_err(|e| CliError::Failure(format!("--out {}: {e}", a.out.display())))?;
    let ad = renderer.adapter();
    eprintln!(
        "wrote {} ({}x{}, {:?} on {})",
        a.out.display(),
        image.width(),
        image.height(),
        ad.backend,
        ad.name
    );
    Ok(())
}
