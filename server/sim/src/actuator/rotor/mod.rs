//! The rotor-level truth (MODEL.md §1, Chapter 4.1.3).

mod aero;

pub use aero::{MotorModel, RotorAero, RotorLoad, RotorLoads4, hub_climb_velocities, induced_ratio_descent};
