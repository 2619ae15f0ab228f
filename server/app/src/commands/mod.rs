//! Sub-commands beyond `simulate`: `render`, `compare`, `certify`, `sweep`, `openapi`.

pub mod certify;
pub mod compare;
pub mod openapi;
pub mod render;
pub mod sweep;
