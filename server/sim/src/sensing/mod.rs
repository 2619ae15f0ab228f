//! What the controllers see: the sensors (gyro, accelerometer, barometer,
//! optional position fix) with their noise, and the state estimator that
//! turns the readings into attitude and altitude (MODEL.md §1, "Sensors").

mod noise;
mod sensors;
mod state_estimator;

pub use noise::Gauss;
pub use sensors::{SensedTruth, SensorConfig, SensorMode, SensorReading, Sensors};
pub use state_estimator::{Estimator, StateEstimate};
