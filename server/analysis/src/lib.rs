//! Aerobat analysis: the domain glue between the simulator (`aerobat-sim`)
//! and the certificates and optimizer (`aerobat-lmi`) that the command line
//! and the HTTP/WebSocket API share, so both are thin front ends over the
//! same calls:
//!
//! - [`config`]: the one parser of run configurations (migrate, deserialise
//!   with field paths, resolve once);
//! - [`certificates`]: the certificate chain of a run — Proposition 2.5 and
//!   its bounds (2.63), (2.72), (3.2) for the linear controller, the hull
//!   checks (4.26)–(4.27) and (5.40) for the adaptive designs;
//! - [`sweep`]: the simulate hook of a gain sweep (ρ_sim (2.75) next to
//!   ρ_bound (3.2)) and the check of a maneuver against a grid's `[plant]`;
//! - [`bounds_flight`]: the bounds (2.63), (2.72) against a flight of the
//!   full simulator;
//! - [`compact`]: a run downsampled for plots and the live socket;
//! - [`excitation`]: the persistent-excitation figures (4.50)–(4.52) of a run;
//! - [`region`]: certified-region maps over two parameters of a configuration;
//! - [`reproduction`]: the reproduction report — every figure of MODEL.md §6
//!   next to ours, computed when it is asked for.
//!
//! Why a crate of its own rather than `aerobat-lmi` depending on
//! `aerobat-sim`: `aerobat-lmi` stays a pure numerics crate (SDPs, bounds,
//! the grid sweep) that builds and tests without the simulator, and
//! `aerobat-sim` stays pure and deterministic without the solver; what needs
//! both lives here, and the binary (`aerobat`) keeps only its front ends.
//! No I/O beyond what a sweep hook's simulation does: no files, no async.

pub mod bounds_flight;
pub mod certificates;
pub mod compact;
pub mod config;
pub mod excitation;
pub mod region;
pub mod reproduction;
pub mod sweep;
