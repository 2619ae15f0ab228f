//! What to draw: image size, camera, colouring, layers and pose times.
//! Plain data (serde), validated by the renderer with errors naming the field.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::{RenderError, RenderResult};

/// Smallest accepted image, pixels (width, height).
pub const MIN_SIZE: (u32, u32) = (320, 180);
/// Largest accepted image, pixels (width, height).
pub const MAX_SIZE: (u32, u32) = (3840, 2160);
/// Accepted range of [`TimelapseRequest::poses`].
pub const POSES_RANGE: std::ops::RangeInclusive<u32> = 1..=64;
/// Accepted range of a vehicle scale factor.
pub const VEHICLE_SCALE_RANGE: std::ops::RangeInclusive<f64> = 1.0..=200.0;

/// Output size in pixels, from [`MIN_SIZE`] to [`MAX_SIZE`] per axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ImageSize {
    pub width: u32,
    pub height: u32,
}

impl ImageSize {
    pub const THUMBNAIL: ImageSize = ImageSize {
        width: 320,
        height: 180,
    };
    pub const HD: ImageSize = ImageSize {
        width: 1280,
        height: 720,
    };
    pub const FULL_HD: ImageSize = ImageSize {
        width: 1920,
        height: 1080,
    };

    pub const fn new(width: u32, height: u32) -> Self {
        ImageSize { width, height }
    }

    /// Checks both axes against [`MIN_SIZE`]..=[`MAX_SIZE`].
    pub fn validate(&self) -> RenderResult<()> {
        let allowed = |lo: u32, hi: u32| format!("{lo}..={hi} px");
        if !(MIN_SIZE.0..=MAX_SIZE.0).contains(&self.width) {
            return Err(RenderError::bad_field(
                "size.width",
                self.width,
                allowed(MIN_SIZE.0, MAX_SIZE.0),
            ));
        }
        if !(MIN_SIZE.1..=MAX_SIZE.1).contains(&self.height) {
            return Err(RenderError::bad_field(
                "size.height",
                self.height,
                allowed(MIN_SIZE.1, MAX_SIZE.1),
            ));
        }
        Ok(())
    }
}

impl Default for ImageSize {
    fn default() -> Self {
        ImageSize::HD
    }
}

impl fmt::Display for ImageSize {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}x{}", self.width, self.height)
    }
}

/// Parses `"1920x1080"` and validates the range.
impl FromStr for ImageSize {
    type Err = RenderError;
    fn from_str(s: &str) -> RenderResult<Self> {
        let bad = || RenderError::bad_field("size", s, "WIDTHxHEIGHT, e.g. 1920x1080");
        let (w, h) = s.trim().split_once(['x', 'X']).ok_or_else(bad)?;
        let size = ImageSize {
            width: w.trim().parse().map_err(|_| bad())?,
            height: h.trim().parse().map_err(|_| bad())?,
        };
        size.validate()?;
        Ok(size)
    }
}

/// Named camera placements, framed automatically on the run's bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum CameraPreset {
    /// Looking along +n2: n1 to the right, n3 up (the seed's side views).
    Side,
    /// From the −n1/−n2 quadrant, 25° above the horizon.
    #[default]
    Oblique,
    /// From above, n1 to the right, n2 up.
    Top,
    /// Behind and above the vehicle at the frame time, looking at it, heading-aligned.
    Follow,
}

impl CameraPreset {
    pub const ALL: [CameraPreset; 4] = [
        CameraPreset::Side,
        CameraPreset::Oblique,
        CameraPreset::Top,
        CameraPreset::Follow,
    ];

    pub fn name(self) -> &'static str {
        match self {
            CameraPreset::Side => "side",
            CameraPreset::Oblique => "oblique",
            CameraPreset::Top => "top",
            CameraPreset::Follow => "follow",
        }
    }
}

impl FromStr for CameraPreset {
    type Err = RenderError;
    fn from_str(s: &str) -> RenderResult<Self> {
        CameraPreset::ALL
            .into_iter()
            .find(|p| p.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| RenderError::bad_field("camera", s, "side | oblique | top | follow"))
    }
}

/// An explicit pinhole camera in the inertial frame N (n3 up), metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ExplicitCamera {
    pub eye_world_m: [f64; 3],
    pub target_world_m: [f64; 3],
    /// Up direction in N; need not be unit, must not be parallel to the view direction.
    #[serde(default = "default_up")]
    pub up_world: [f64; 3],
    /// Vertical field of view, degrees (1..=120).
    #[serde(default = "default_fov")]
    pub vfov_deg: f64,
}

fn default_up() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}
fn default_fov() -> f64 {
    DEFAULT_VFOV_DEG
}

/// Vertical field of view of the presets, degrees.
pub const DEFAULT_VFOV_DEG: f64 = 35.0;

/// A preset or an explicit camera. JSON: `"oblique"` or
/// `{"eye_world_m": [..], "target_world_m": [..], "up_world": [..], "vfov_deg": 35}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(untagged)]
pub enum CameraSpec {
    Preset(CameraPreset),
    Explicit(ExplicitCamera),
}

impl Default for CameraSpec {
    fn default() -> Self {
        CameraSpec::Preset(CameraPreset::default())
    }
}

impl From<CameraPreset> for CameraSpec {
    fn from(p: CameraPreset) -> Self {
        CameraSpec::Preset(p)
    }
}

impl From<ExplicitCamera> for CameraSpec {
    fn from(c: ExplicitCamera) -> Self {
        CameraSpec::Explicit(c)
    }
}

/// What the trajectory's colour shows (a legend explains it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum ColorBy {
    /// Time since the start of the run, s (viridis).
    #[default]
    Time,
    /// |e_ω| = |ω − ω_d|, rad/s (plasma).
    EOmega,
    /// Flight phase (hover, climb, maneuver, DR-1, DR-2), discrete colours.
    Phase,
}

impl FromStr for ColorBy {
    type Err = RenderError;
    fn from_str(s: &str) -> RenderResult<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "time" => Ok(ColorBy::Time),
            "e_omega" | "eomega" | "e-omega" => Ok(ColorBy::EOmega),
            "phase" => Ok(ColorBy::Phase),
            _ => Err(RenderError::bad_field(
                "color_by",
                s,
                "time | e_omega | phase",
            )),
        }
    }
}

/// Which parts of the scene to draw. All on by default.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct Layers {
    /// Ground grid at n3 = 0 with scale numbers in metres.
    pub grid: bool,
    /// Trajectory tube (and its shadow on the ground).
    pub trajectory: bool,
    /// Vehicle mesh at the pose time(s).
    pub vehicle: bool,
    /// Per-rotor thrust arrows along b3, length ∝ thrust.
    pub thrust: bool,
    /// Body axes b1 (red), b2 (green), b3 (blue).
    pub body_axes: bool,
    /// Colour legend, grid spacing and vehicle scale note.
    pub legend: bool,
}

impl Default for Layers {
    fn default() -> Self {
        Layers {
            grid: true,
            trajectory: true,
            vehicle: true,
            thrust: true,
            body_axes: true,
            legend: true,
        }
    }
}

/// One frame: the vehicle at time `t_s` over the whole trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct FrameRequest {
    pub size: ImageSize,
    pub camera: CameraSpec,
    pub color_by: ColorBy,
    pub layers: Layers,
    /// Time of the vehicle pose, s since the start of the run (None: the last sample).
    pub t_s: Option<f64>,
    /// Vehicle drawn this many times its true size (None: chosen from the
    /// scene size so it stays visible; the legend states the factor).
    pub vehicle_scale: Option<f64>,
}

impl FrameRequest {
    /// A 320×180 thumbnail with the given preset (for preset/permalink cards).
    pub fn thumbnail(camera: CameraPreset) -> Self {
        FrameRequest {
            size: ImageSize::THUMBNAIL,
            camera: camera.into(),
            ..FrameRequest::default()
        }
    }
}

/// A time-lapse composite: `poses` vehicle poses evenly spaced in time
/// between `start_s` and `end_s` (the seed's Fig. 2.8 style), over the trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(default)]
pub struct TimelapseRequest {
    pub size: ImageSize,
    pub camera: CameraSpec,
    pub color_by: ColorBy,
    pub layers: Layers,
    /// Number of poses, [`POSES_RANGE`]; with one pose it is drawn at `start_s`.
    pub poses: u32,
    /// First pose time, s (None: first sample).
    pub start_s: Option<f64>,
    /// Last pose time, s (None: last sample).
    pub end_s: Option<f64>,
    /// See [`FrameRequest::vehicle_scale`].
    pub vehicle_scale: Option<f64>,
}

impl Default for TimelapseRequest {
    fn default() -> Self {
        TimelapseRequest {
            size: ImageSize::default(),
            camera: CameraPreset::Side.into(),
            color_by: ColorBy::default(),
            layers: Layers::default(),
            poses: 12,
            start_s: None,
            end_s: None,
            vehicle_scale: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn size_validation_names_the_field_and_range() {
        assert!(ImageSize::new(320, 180).validate().is_ok());
        assert!(ImageSize::new(3840, 2160).validate().is_ok());
        let e = ImageSize::new(319, 180).validate().unwrap_err().to_string();
        assert!(e.contains("size.width") && e.contains("320..=3840"), "{e}");
        let e = ImageSize::new(640, 2161)
            .validate()
            .unwrap_err()
            .to_string();
        assert!(e.contains("size.height") && e.contains("180..=2160"), "{e}");
        assert_eq!(
            "1920x1080".parse::<ImageSize>().unwrap(),
            ImageSize::FULL_HD
        );
        assert!("1920*1080".parse::<ImageSize>().is_err());
        assert!("100x100".parse::<ImageSize>().is_err());
    }

    #[test]
    fn names_parse() {
        for p in CameraPreset::ALL {
            assert_eq!(p.name().parse::<CameraPreset>().unwrap(), p);
        }
        assert!("front".parse::<CameraPreset>().is_err());
        assert_eq!("e_omega".parse::<ColorBy>().unwrap(), ColorBy::EOmega);
    }

    #[test]
    fn requests_round_trip_through_json() {
        let r = FrameRequest {
            camera: CameraSpec::Explicit(ExplicitCamera {
                eye_world_m: [1.0, 2.0, 3.0],
                target_world_m: [0.0, 0.0, 1.0],
                up_world: [0.0, 0.0, 1.0],
                vfov_deg: 40.0,
            }),
            t_s: Some(1.5),
            ..FrameRequest::default()
        };
        let s = serde_json::to_string(&r).unwrap();
        assert_eq!(serde_json::from_str::<FrameRequest>(&s).unwrap(), r);
        let t: TimelapseRequest = serde_json::from_str(r#"{"camera":"top","poses":8}"#).unwrap();
        assert_eq!(t.camera, CameraSpec::Preset(CameraPreset::Top));
        assert_eq!(t.poses, 8);
        assert_eq!(t.size, ImageSize::HD);
    }
}
