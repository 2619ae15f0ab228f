//! The messages of the live protocol (docs/API.md, `GET /api/live`, v1) as
//! types: [`LiveRequest`] from the client, [`LiveReply`] from the server
//! (the JSON header of a binary frame is a `result` too). Both are
//! components of the OpenAPI document, so the browser's types are generated
//! from them like every HTTP body's. [`super::live`] reads a request field
//! by field (an error names the field) into a `LiveRequest` and writes
//! nothing but `LiveReply`s.

use aerobat_analysis::compact::CompactRun;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;

use super::error::ErrorDetail;

/// How results travel: JSON text frames, or binary frames
/// ([`super::binary`]) with the columns as little-endian typed arrays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    #[default]
    Json,
    Binary,
}

/// A message from the client. Every accepted `config` or `patch` asks for a
/// run; a newer one supersedes every older one not yet answered.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum LiveRequest {
    /// A whole configuration: the base later patches apply to.
    Config {
        /// Protocol version (1).
        #[schema(minimum = 1, maximum = 1)]
        v: u64,
        /// The client's number for the request, echoed in its answer.
        id: u64,
        /// A `RunConfig`.
        #[schema(value_type = aerobat_sim::RunConfig)]
        config: Value,
        /// Most samples per column (2 to the server's limit; kept for the
        /// connection; default 2000).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        #[schema(minimum = 2)]
        max_points: Option<usize>,
        /// How results travel from now on (kept for the connection).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        format: Option<Format>,
    },
    /// An RFC 7386 JSON merge patch of the configuration the server holds.
    Patch {
        /// Protocol version (1).
        #[schema(minimum = 1, maximum = 1)]
        v: u64,
        /// The client's number for the request, echoed in its answer.
        id: u64,
        /// The merge patch (an object; `null` removes a member).
        #[schema(value_type = std::collections::HashMap<String, serde_json::Value>)]
        patch: Value,
        /// As in `config`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        #[schema(minimum = 2)]
        max_points: Option<usize>,
        /// As in `config`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        format: Option<Format>,
    },
    /// Asks for a `pong`.
    Ping {
        /// Protocol version (1).
        #[schema(minimum = 1, maximum = 1)]
        v: u64,
        /// Echoed in the `pong`.
        id: u64,
    },
}

/// A message from the server.
#[derive(Debug, Serialize, ToSchema)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum LiveReply<'a> {
    /// The run asked for by request `id` (a simulation). In a binary frame
    /// `run.columns` gives each column's place in the data section.
    Result {
        /// Protocol version (1).
        v: u64,
        id: u64,
        /// Server time from receiving the request to the result, ms.
        elapsed_ms: f64,
        run: &'a CompactRun,
    },
    /// Request `id` was refused (`null` when its id was unreadable); the
    /// configuration the server holds stays as it was.
    Error {
        /// Protocol version (1).
        v: u64,
        id: Option<u64>,
        error: &'a ErrorDetail,
    },
    /// The answer to a `ping`.
    Pong {
        /// Protocol version (1).
        v: u64,
        id: u64,
    },
    /// Request `id` was replaced by a newer one before its result was sent.
    Superseded {
        /// Protocol version (1).
        v: u64,
        id: u64,
    },
}
