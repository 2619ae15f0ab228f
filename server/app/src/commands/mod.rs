//! Sub-commands beyond `simulate`: `render`, `compare`, `certify`.

pub mod certify;
pub mod compare;
pub mod render;
pub mod sweep;
