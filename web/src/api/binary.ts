// Binary live results (docs/API.md "Binary results"): a JSON header and the
// telemetry columns as little-endian typed arrays, read as views without
// copying or parsing number text. The server writes them in
// server/app/src/server/binary.rs.

import type { components } from './generated/openapi';
import type { CompactRun, LiveReply } from './types';

/** A `result` message with its columns decoded (typed-array views). */
export type BinaryResult = Omit<Extract<LiveReply, { type: 'result' }>, 'run'> & { run: CompactRun };

/** A column's place in the data section (the header's `run.columns`). */
type Layout = components['schemas']['ColumnLayout'];

const MAGIC = 'ABR1';

/** Decodes one binary frame; throws with the reason when it is not one. */
export function decodeBinaryResult(buf: ArrayBuffer): BinaryResult {
  if (buf.byteLength < 8) throw new Error(`binary frame of ${buf.byteLength} bytes`);
  const head = new Uint8Array(buf, 0, 4);
  const magic = String.fromCharCode(...head);
  if (magic !== MAGIC) throw new Error(`binary frame with magic ${JSON.stringify(magic)}`);
  const h = new DataView(buf).getUint32(4, true);
  if (8 + h > buf.byteLength) throw new Error(`header of ${h} bytes in a frame of ${buf.byteLength}`);
  const msg = JSON.parse(new TextDecoder().decode(new Uint8Array(buf, 8, h))) as BinaryResult & {
    run: { columns: Record<string, Layout> };
  };
  const data = Math.ceil((8 + h) / 8) * 8;
  const columns: Record<string, ArrayLike<number>> = {};
  for (const [name, l] of Object.entries(msg.run.columns)) {
    const at = data + l.offset;
    const size = l.type === 'f64' ? 8 : l.type === 'f32' ? 4 : 1;
    if (at % size !== 0 || at + l.len * size > buf.byteLength) {
      throw new Error(`column ${name} (${l.type} × ${l.len} at ${at}) outside the frame`);
    }
    columns[name] =
      l.type === 'f64'
        ? new Float64Array(buf, at, l.len)
        : l.type === 'f32'
          ? new Float32Array(buf, at, l.len)
          : new Uint8Array(buf, at, l.len);
  }
  return { ...msg, run: { ...msg.run, columns } };
}
