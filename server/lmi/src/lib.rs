//! Aerobat stability certificates, bounds and gain optimizer (clarabel).
//!
//! Chapter 2.2.3 and Chapter 3 of the seed dissertation (MODEL.md §4–5) as a
//! library: the Proposition 2.5 certificate of the linear aerobatic controller
//! (2.12) with its bounds (2.63), (2.72), (3.2); an infeasibility diagnosis;
//! the backstepping/adaptive conditions (4.26)–(4.27) and (5.40); the gain
//! optimizer of sub-problem (3.8) (Charnes–Cooper SDP and the seed's
//! bisection); and a resumable, sharded parallel sweep over a grid such as
//! Table 3.1. All inputs and outputs are SI and serde-serialisable; the
//! solver works in scaled units ([`SCALE`]). See `docs/lmi.md`.

mod backstepping;
mod certificate;
mod chapter3;
mod diagnosis;
mod error;
mod extend;
mod formulation;
mod grid;
mod merge;
mod model;
mod optimizer;
pub mod parquet_out;
mod sdp;
mod shard_env;
mod sweep;
mod verify;

pub use backstepping::{
    BacksteppingInput, HULL_REL_MARGIN, HullCheck, ModularWeights, VertexEig, best_q1,
    certify_backstepping, check_backstepping, check_modular,
};
pub use certificate::{
    Bounds, BoundsQuery, Certificate, CertificateObjective, CertifySettings, Rhos, certify,
    verify_certificate,
};
pub use chapter3::{
    Assumption, AxisExtension, Chapter3, EdgeAdvice, ExtensionReport, ExtensionStep,
    MAX_EXTENDED_POINTS, MAX_EXTENSIONS, PlantCheck, PlantMismatch, RankCorrelation, assumptions,
    average_ranks, edge_advice, extend_axis, extended_grid, rank_correlations, spearman,
};
pub use diagnosis::{BlockMargin, Diagnosis, diagnose};
pub use error::{LmiError, LmiResult};
pub use extend::{ExtendLimits, extension_path, run_sweep_extending};
pub use grid::{
    Axis, BoundsSettings, Grid, GridAxes, GridCoords, GridFile, MAX_AXIS_POINTS, VehicleInfo,
};
pub use merge::{
    Assumptions, MANIFEST_FORMAT, MergeSummary, ShardManifest, join_partial, merge_shards,
    merge_shards_of, shard_csv, shard_manifest_path, shard_stem, write_manifest,
};
pub use model::{CertificateInput, SCALE, flip_jacobian, flip_jacobian_sym};
pub use optimizer::{
    GainPoint, Method, Plant, PointStatus, SplitGroup, SubproblemSettings, SubproblemSolution,
    solve_subproblem, split_axis,
};
pub use parquet_out::{
    ColumnData, ColumnKind, csv_to_parquet, read_parquet, write_parquet, write_table,
};
pub use shard_env::{SHARD_COUNT_VAR, shard_from_env};
pub use sweep::{
    BestPoint, COLUMNS, LEGACY_COLUMNS, PointHook, Progress, Shard, StatusCounts, SweepOptions,
    SweepRow, SweepSummary, migrate_columns, parquet_path, read_sweep, run_sweep,
};
pub use verify::{BLOCK_NAMES, BlockEig, Margins, Verification};
