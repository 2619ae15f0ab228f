//! The binary frames of the live protocol's `result` message
//! ([`LiveReply::Result`] is the whole JSON text frame, and the header of a
//! binary one; docs/API.md, "Binary results"): the result's metadata as JSON and the
//! telemetry columns as little-endian typed arrays, so a browser reads them
//! as `Float32Array` views instead of parsing a megabyte of number text.
//!
//! Frame: `b"ABR1"` | header length `H` (u32, LE) | `H` bytes of UTF-8 JSON
//! | zero padding to a multiple of 8 | the data section. The header is the
//! JSON result message (`v`, `type`, `id`, `elapsed_ms`, `run`) with
//! `run.columns` mapping each name to `{"type": "f64"|"f32"|"u8", "offset",
//! "len"}`; `offset` is in bytes from the start of the data section and a
//! multiple of 8, so every column is aligned for a typed-array view.

use aerobat_analysis::compact::{ColumnType, CompactRun};

use super::live_messages::LiveReply;

/// The first four bytes of every binary frame.
pub const MAGIC: &[u8; 4] = b"ABR1";

fn align8(n: usize) -> usize {
    n.div_ceil(8) * 8
}

/// Encodes one `result` message as a binary frame.
pub fn encode_result(
    version: u64,
    id: u64,
    elapsed_ms: f64,
    mut run: CompactRun,
) -> Result<Vec<u8>, serde_json::Error> {
    run.columns.serialize_layout_only();
    let header = serde_json::to_vec(&LiveReply::Result {
        v: version,
        id,
        elapsed_ms,
        run: &run,
    })?;
    let data_start = align8(8 + header.len());
    let data_len = run
        .columns
        .layout()
        .map(|(_, ty, at, vals)| at + vals.len() * ty.size())
        .last()
        .unwrap_or(0);
    let mut out = Vec::with_capacity(data_start + data_len);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(header.len() as u32).to_le_bytes());
    out.extend_from_slice(&header);
    for (_, ty, at, vals) in run.columns.layout() {
        out.resize(data_start + at, 0);
        match ty {
            ColumnType::F64 => vals
                .iter()
                .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
            ColumnType::F32 => vals
                .iter()
                .for_each(|x| out.extend_from_slice(&(*x as f32).to_le_bytes())),
            ColumnType::U8 => vals.iter().for_each(|x| out.push(*x as u8)),
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use aerobat_analysis::compact::compact;
    use serde_json::{Map, Value, json};

    /// A reader written from the documented layout (as the browser reads it).
    fn decode(frame: &[u8]) -> Value {
        assert_eq!(&frame[..4], MAGIC);
        let h = u32::from_le_bytes(frame[4..8].try_into().unwrap()) as usize;
        let mut msg: Value = serde_json::from_slice(&frame[8..8 + h]).unwrap();
        let data = align8(8 + h);
        let layout = msg["run"]["columns"].as_object().unwrap().clone();
        let mut cols = Map::new();
        for (name, l) in layout {
            let (off, len) = (
                l["offset"].as_u64().unwrap() as usize,
                l["len"].as_u64().unwrap() as usize,
            );
            assert_eq!(off % 8, 0, "{name} aligned");
            let at = data + off;
            let vals: Vec<Value> = match l["type"].as_str().unwrap() {
                "f64" => (0..len)
                    .map(|i| {
                        let b = &frame[at + 8 * i..at + 8 * i + 8];
                        json!(f64::from_le_bytes(b.try_into().unwrap()))
                    })
                    .collect(),
                "f32" => (0..len)
                    .map(|i| {
                        let b = &frame[at + 4 * i..at + 4 * i + 4];
                        json!(f32::from_le_bytes(b.try_into().unwrap()))
                    })
                    .collect(),
                "u8" => (0..len).map(|i| json!(frame[at + i])).collect(),
                t => panic!("type {t}"),
            };
            cols.insert(name, Value::Array(vals));
        }
        msg["run"]["columns"] = Value::Object(cols);
        msg
    }

    #[test]
    fn binary_frame_carries_exactly_the_json_result() {
        let text = include_str!("../../../../assets/presets/flip1-b1.json");
        let cfg = aerobat_sim::RunConfig::from_json(text).unwrap();
        let run = aerobat_sim::simulate(&cfg).unwrap();
        let c = compact(&run, 301);
        // Through text, as a client reads it (f32 fields parse from their
        // shortest decimal on both sides).
        let json_run: Value = serde_json::from_str(&serde_json::to_string(&c).unwrap()).unwrap();
        let metrics_text = serde_json::to_string(&c.metrics).unwrap();
        let frame = encode_result(1, 7, 1.5, c).unwrap();
        // Fields keep the JSON form's order (a client may compare texts).
        let h = u32::from_le_bytes(frame[4..8].try_into().unwrap()) as usize;
        let header = std::str::from_utf8(&frame[8..8 + h]).unwrap();
        assert!(header.contains(&metrics_text), "{header}");
        let msg = decode(&frame);
        assert_eq!(msg["type"], "result");
        assert_eq!(msg["id"], 7);
        assert_eq!(msg["elapsed_ms"], 1.5);
        // Every field and every column value as the JSON form has it (f32
        // columns compared as f32: the text holds their shortest decimal).
        let mut meta = msg["run"].clone();
        let mut want_meta = json_run.clone();
        let cols = meta["columns"].take();
        let want_cols = want_meta["columns"].take();
        assert_eq!(meta, want_meta);
        let (cols, want_cols) = (cols.as_object().unwrap(), want_cols.as_object().unwrap());
        assert_eq!(
            cols.keys().collect::<Vec<_>>(),
            want_cols.keys().collect::<Vec<_>>()
        );
        for (name, want) in want_cols {
            let (got, want) = (cols[name].as_array().unwrap(), want.as_array().unwrap());
            assert_eq!(got.len(), want.len(), "{name}");
            for (g, w) in got.iter().zip(want) {
                let (g, w) = (g.as_f64().unwrap(), w.as_f64().unwrap());
                match ColumnType::of(name) {
                    ColumnType::F32 => assert_eq!(g as f32, w as f32, "{name}"),
                    _ => assert_eq!(g, w, "{name}"),
                }
            }
        }
        // And much smaller than the text.
        let text_len = serde_json::to_string(&json_run).unwrap().len();
        assert!(frame.len() * 2 < text_len, "{} vs {text_len}", frame.len());
    }
}
