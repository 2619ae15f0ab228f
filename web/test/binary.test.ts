// Binary live results: a frame built from the documented layout (docs/API.md
// "Binary results") decodes to the same run with typed-array columns; a
// truncated or foreign frame is refused.
import { describe, expect, it } from 'vitest';
import { decodeBinaryResult } from '../src/api/binary';

function frame(columns: Record<string, { type: 'f64' | 'f32' | 'u8'; values: number[] }>, extra: Record<string, unknown> = {}): ArrayBuffer {
  const layout: Record<string, { type: string; offset: number; len: number }> = {};
  let off = 0;
  for (const [name, c] of Object.entries(columns)) {
    off = Math.ceil(off / 8) * 8;
    layout[name] = { type: c.type, offset: off, len: c.values.length };
    off += c.values.length * (c.type === 'f64' ? 8 : c.type === 'f32' ? 4 : 1);
  }
  const header = new TextEncoder().encode(
    JSON.stringify({ v: 1, type: 'result', id: 9, elapsed_ms: 2.5, run: { kind: 'simulation', metrics: { rho_rad: 0.5 }, ...extra, columns: layout } }),
  );
  const data = Math.ceil((8 + header.length) / 8) * 8;
  const buf = new ArrayBuffer(data + Math.ceil(off / 8) * 8);
  new Uint8Array(buf).set([65, 66, 82, 49], 0); // "ABR1"
  new DataView(buf).setUint32(4, header.length, true);
  new Uint8Array(buf).set(header, 8);
  const dv = new DataView(buf);
  for (const [name, c] of Object.entries(columns)) {
    const l = layout[name]!;
    c.values.forEach((v, i) => {
      const at = data + l.offset;
      if (c.type === 'f64') dv.setFloat64(at + 8 * i, v, true);
      else if (c.type === 'f32') dv.setFloat32(at + 4 * i, v, true);
      else dv.setUint8(at + i, v);
    });
  }
  return buf;
}

describe('binary live results', () => {
  it('decodes the header and every column', () => {
    const buf = frame({
      t_s: { type: 'f64', values: [0, 0.002, 0.004] },
      phase: { type: 'u8', values: [0, 1, 2] },
      omega_b1_rad_s: { type: 'f32', values: [1.5, -2.25, 3.1] },
    });
    const m = decodeBinaryResult(buf);
    expect(m.type).toBe('result');
    expect(m.id).toBe(9);
    expect(m.elapsed_ms).toBe(2.5);
    expect(m.run.metrics).toEqual({ rho_rad: 0.5 });
    expect(Array.from(m.run.columns.t_s!)).toEqual([0, 0.002, 0.004]);
    expect(Array.from(m.run.columns.phase!)).toEqual([0, 1, 2]);
    expect(m.run.columns.omega_b1_rad_s).toBeInstanceOf(Float32Array);
    expect(Array.from(m.run.columns.omega_b1_rad_s!)).toEqual([1.5, -2.25, Math.fround(3.1)]);
  });

  it('refuses frames that are not results', () => {
    const good = frame({ t_s: { type: 'f64', values: [0, 1] } });
    const bad = good.slice(0);
    new Uint8Array(bad)[0] = 88;
    expect(() => decodeBinaryResult(bad)).toThrow(/magic/);
    expect(() => decodeBinaryResult(good.slice(0, good.byteLength - 8))).toThrow(/outside the frame/);
    expect(() => decodeBinaryResult(new ArrayBuffer(3))).toThrow(/3 bytes/);
  });
});
