//! The vehicle: its parameters (built-in airframes and TOML files) and the
//! X-layout rotor geometry with the thrust and torque allocation (MODEL.md §1,
//! "Mixing").

mod mixer;
mod parameters;

pub use mixer::{AXIS_SATURATION_RTOL, Allocation, Mixer, ROTOR_XY, YAW_SIGN};
pub use parameters::{
    Quantity, Quantity3, Vehicle, VehicleFile, builtin, builtin_file, builtin_ids,
};
pub(crate) use parameters::{check_quantities, field_from_toml_error};
