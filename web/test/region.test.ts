import { describe, expect, it } from 'vitest';
import {
  RegionGrid,
  UNCERTIFIED,
  axisSpan,
  cellColor,
  cellCoord,
  coordValue,
  decayExtent,
  decayScale,
  scaleUnit,
  scaleValue,
  describeCell,
  initialRange,
  loadCell,
  nodeSpan,
  contourCoord,
  ticks,
  writeField,
  type AxisMap,
} from '../src/state/region';
import { ramp } from '../src/state/sweep';
import { ConfigStore } from '../src/state/store';
import type { RegionCell } from '../src/api/region';
import type { JsonObject, RunConfig } from '../src/api/types';

function cell(ix: number, iy: number, over: Partial<RegionCell> = {}): RegionCell {
  return { ix, iy, x: ix, y: iy, certified: true, decay_rate_per_s: 10 + ix, rho_bound_rad: 0.1, margin: null, binding_block: null, level: 0, ...over };
}

/** The nodes of one level: not yet computed, ix % s == 0 && iy % s == 0. */
function level(n: number, s: number, done: Set<number>): RegionCell[] {
  const out: RegionCell[] = [];
  for (let iy = 0; iy < n; iy += s) {
    for (let ix = 0; ix < n; ix += s) {
      if (done.has(iy * n + ix)) continue;
      done.add(iy * n + ix);
      out.push(cell(ix, iy));
    }
  }
  return out;
}

describe('progressive levels: node → block', () => {
  it('draws each node over half a stride either side, tiling the axis, coarsest first', () => {
    for (const n of [2, 7, 8, 10, 31, 50, 100]) {
      for (const s of [1, 2, 4, 8, 16].filter((x) => x < n || x === 1)) {
        let end = 0;
        for (let i = 0; i < n; i += s) {
          const [c0, c1] = nodeSpan(i, s, n);
          expect(c0, `n = ${n}, stride ${s}, node ${i}`).toBeCloseTo(end);
          expect(c0).toBeLessThanOrEqual(i + 0.5);
          expect(c1).toBeGreaterThanOrEqual(i + 0.5);
          end = c1;
        }
        expect(end, `n = ${n}, stride ${s}`).toBe(n);
      }
    }
    // The edge between two nodes of stride s is at the server's contour: node index i + s/2, cell i + s/2 + 0.5.
    expect(nodeSpan(0, 4, 8)).toEqual([0, 2.5]);
    expect(nodeSpan(4, 4, 8)).toEqual([2.5, 8]);
    const g = new RegionGrid(8);
    g.add([cell(2, 2)], 2);
    g.add([cell(0, 0), cell(4, 4)], 4);
    expect(g.blocks().map((q) => [q.cell.ix, q.cell.iy])).toEqual([[0, 0], [4, 4], [2, 2]]);
  });

  it('draws each node over the cells nearest to it until finer nodes arrive', () => {
    const n = 8;
    const g = new RegionGrid(n);
    const done = new Set<number>();
    g.add(level(n, 4, done), 4);
    expect(g.count).toBe(4);
    // Every cell shows one of the four coarse nodes: the one nearest to it.
    expect(g.shown(1, 1)).toMatchObject({ ix: 0, iy: 0 });
    expect(g.shown(2, 1)).toMatchObject({ ix: 4, iy: 0 });
    expect(g.shown(7, 7)).toMatchObject({ ix: 4, iy: 4 });
    g.add(level(n, 2, done), 2);
    expect(g.count).toBe(16);
    // (0, 0) was not computed again: it keeps the cells nearest to it on the stride-2 lattice
    // (a cell halfway between two nodes goes to the upper one), as (4, 4) does; (2, 1) now shows (2, 2).
    expect(g.shown(0, 0)).toMatchObject({ ix: 0, iy: 0 });
    expect(g.shown(1, 0)).toMatchObject({ ix: 2, iy: 0 });
    expect(g.shown(1, 1)).toMatchObject({ ix: 2, iy: 2 });
    expect(g.shown(3, 3)).toMatchObject({ ix: 4, iy: 4 });
    expect(g.shown(2, 1)).toMatchObject({ ix: 2, iy: 2 });
    expect(g.shown(7, 7)).toMatchObject({ ix: 6, iy: 6 });
    g.add(level(n, 1, done), 1);
    expect(g.count).toBe(64);
    for (let iy = 0; iy < n; iy++) for (let ix = 0; ix < n; ix++) expect(g.shown(ix, iy)).toMatchObject({ ix, iy });
    expect(g.blocks()).toHaveLength(64);
  });

  it('keeps a finer node when a coarser one arrives later', () => {
    const g = new RegionGrid(8);
    g.add([cell(5, 5)], 1);
    g.add([cell(4, 4)], 4);
    expect(g.shown(5, 5)).toMatchObject({ ix: 5, iy: 5 });
    expect(g.shown(6, 6)).toMatchObject({ ix: 4, iy: 4 });
    expect(g.shown(0, 0)).toBeNull();
    expect(g.shown(-1, 0)).toBeNull();
  });
});

describe('axes', () => {
  const lin: AxisMap = { lo: 0, hi: 10, scale: 'linear', n: 11 };
  const log: AxisMap = { lo: 1, hi: 1000, scale: 'log', n: 4 };

  it('puts node i at the centre of cell i, linear and log', () => {
    expect(cellCoord(0, lin)).toBeCloseTo(0.5);
    expect(cellCoord(10, lin)).toBeCloseTo(10.5);
    expect(cellCoord(5, lin)).toBeCloseTo(5.5);
    expect(cellCoord(1, log)).toBeCloseTo(0.5);
    expect(cellCoord(10, log)).toBeCloseTo(1.5);
    expect(cellCoord(100, log)).toBeCloseTo(2.5);
    expect(cellCoord(1000, log)).toBeCloseTo(3.5);
    for (const a of [lin, log]) for (const c of [0, 0.7, 2, 3.9]) expect(cellCoord(coordValue(c, a), a)).toBeCloseTo(c);
  });

  it('takes contour ends on lo or hi to the edge of the drawn cells', () => {
    expect(contourCoord(0, lin)).toBe(0);
    expect(contourCoord(10, lin)).toBe(11);
    expect(contourCoord(4.5, lin)).toBeCloseTo(5);
    expect(contourCoord(1000, log)).toBe(4);
    expect(contourCoord(Math.sqrt(10), log)).toBeCloseTo(1);
  });

  it('spans half a cell beyond lo and hi (geometric on a log axis)', () => {
    const [a, b] = axisSpan(log);
    expect(a).toBeCloseTo(1 / Math.sqrt(10));
    expect(b).toBeCloseTo(1000 * Math.sqrt(10));
    expect(axisSpan(lin)).toEqual([-0.5, 10.5]);
  });

  it('ticks a linear axis in 1-2-5 steps inside the range', () => {
    expect(ticks(0, 10, 'linear')).toEqual([0, 2, 4, 6, 8, 10]);
    expect(ticks(-0.5, 10.5, 'linear')).toEqual([0, 2, 4, 6, 8, 10]);
    expect(ticks(0.0013, 0.0041, 'linear')).toEqual([0.0015, 0.002, 0.0025, 0.003, 0.0035, 0.004]);
    expect(ticks(5, 5, 'linear')).toEqual([]);
  });

  it('ticks a log axis at decades, with 2 and 5 (and 3) when the range is short', () => {
    expect(ticks(1e-6, 1e-2, 'log')).toEqual([1e-6, 1e-5, 1e-4, 1e-3, 1e-2]);
    expect(ticks(0.5, 60, 'log')).toEqual([0.5, 1, 2, 5, 10, 20, 50]);
    expect(ticks(30, 450, 'log')).toEqual([30, 50, 100, 200, 300]);
    const wide = ticks(1e-12, 1e6, 'log');
    expect(wide.length).toBeLessThanOrEqual(10);
    expect(wide.every((t) => Number.isInteger(Math.round(Math.log10(t) * 1e9) / 1e9))).toBe(true);
  });

  it('starts a range around the configured value, inside the field range', () => {
    expect(initialRange({ min: 1, max: 1000, value: 100 }, 'log')).toEqual([25, 400]);
    expect(initialRange({ min: 50, max: 1000, value: 100 }, 'log')).toEqual([50, 400]);
    expect(initialRange({ min: 0, max: 10, value: 4 }, 'linear')).toEqual([2, 6]);
    expect(initialRange({ min: 0, max: 10, value: 0 }, 'linear')).toEqual([0, 5]);
    expect(initialRange({ min: 0, max: 1e-3, value: 1e-5 }, 'log')).toEqual([2.5e-6, 4e-5]);
  });
});

describe('colour scale', () => {
  it('colours certified cells by decay rate, uncertified cells grey', () => {
    const cells = [cell(0, 0, { decay_rate_per_s: 5 }), cell(1, 0, { decay_rate_per_s: 25 }), cell(2, 0, { certified: false, decay_rate_per_s: null }), null];
    expect(decayExtent(cells)).toEqual({ min: 5, max: 25 });
    const e = decayScale(cells);
    expect(e).toEqual({ min: 5, max: 25, log: false });
    expect(cellColor(cells[0]!, e)).toBe(ramp(0));
    expect(cellColor(cells[1]!, e)).toBe(ramp(1));
    expect(cellColor(cell(3, 0, { decay_rate_per_s: 15 }), e)).toBe(ramp(0.5));
    expect(cellColor(cells[2]!, e)).toBe(UNCERTIFIED);
    expect(ramp(0)).not.toBe(ramp(1));
    expect([ramp(0), ramp(1)]).not.toContain(UNCERTIFIED);
  });
  it('turns logarithmic when the decay rates span a decade or more', () => {
    const e = decayScale([cell(0, 0, { decay_rate_per_s: 0.1 }), cell(1, 0, { decay_rate_per_s: 100 })]);
    expect(e).toEqual({ min: 0.1, max: 100, log: true });
    expect(scaleUnit(10 ** 0.5, e!)).toBeCloseTo(0.5);
    expect(scaleValue(0.5, e!)).toBeCloseTo(10 ** 0.5);
    expect(cellColor(cell(2, 0, { decay_rate_per_s: 10 ** 0.5 }), e)).toBe(ramp(0.5));
    const lin = decayScale([cell(0, 0, { decay_rate_per_s: 2 }), cell(1, 0, { decay_rate_per_s: 19 })])!;
    expect(lin.log).toBe(false);
    expect(scaleValue(0.5, lin)).toBeCloseTo(10.5);
    expect(scaleUnit(10.5, lin)).toBeCloseTo(0.5);
  });
  it('has no extent without a certified decay rate (hull checks)', () => {
    expect(decayScale([cell(0, 0, { certified: false }), cell(1, 0, { decay_rate_per_s: null })])).toBeNull();
    expect(cellColor(cell(1, 0, { decay_rate_per_s: null }), null)).toMatch(/^rgb\(/);
  });
  it('describes a cell as a bound', () => {
    expect(describeCell(cell(0, 0, { decay_rate_per_s: 12.3456, rho_bound_rad: 0.5 }))).toBe('certified (bound) · decay rate ρ3/(2ρ2) = 12.35 1/s · ρ_bound (3.2) = 0.5 rad');
    expect(describeCell(cell(0, 0, { certified: false, decay_rate_per_s: null, rho_bound_rad: null, margin: -0.0123, binding_block: 'P_z' }))).toBe('not certified (bound) · margin t = -0.0123 · binding block P_z');
  });
});

describe('loading a cell into the configuration', () => {
  const base: RunConfig = {
    schema_version: 2,
    vehicle: 'crazyflie2',
    maneuver: { name: 'flip', segments: [{ axis: [1, 0, 0], theta_g_rad: [2, 2.28, 2], omega_max_rad_s: 25 }] },
  };
  /** The controller's gains written out (what views/gains.ts fullGains gives from the catalogue). */
  const complete = (c: RunConfig, key: string): JsonObject | null =>
    key === 'controller' ? { kind: 'linear', k_p: [3e-3, 3e-3, 5e-3], k_i: [1e-5, 1e-5, 2e-5], lambda_per_s: 120, ...(c.controller ?? {}) } : null;

  it('writes a vector component, keeping the other components', () => {
    const c = structuredClone(base);
    expect(writeField(c, 'controller.k_i[0]', 4e-5, complete)).toBe(true);
    expect(c.controller).toEqual({ kind: 'linear', k_p: [3e-3, 3e-3, 5e-3], k_i: [4e-5, 1e-5, 2e-5], lambda_per_s: 120 });
    expect(writeField(c, 'maneuver.segments[0].omega_max_rad_s', 30)).toBe(true);
    expect(c.maneuver.segments[0]!.omega_max_rad_s).toBe(30);
  });

  it('writes only where the configuration holds a number (nothing created, nothing guessed)', () => {
    const c = structuredClone(base);
    expect(writeField(c, 'controller.k_i[0]', 1)).toBe(false);
    expect(writeField(c, 'maneuver.segments[3].omega_max_rad_s', 1)).toBe(false);
    expect(writeField(c, 'vehicle.inertia_scale', 1)).toBe(false);
    expect(writeField(c, 'maneuver.segments[0].axis[5]', 1)).toBe(false);
    expect(writeField(c, 'maneuver.segments[0].new_key', 1)).toBe(false);
    expect(writeField(c, 'controller.no_such_gain', 1, complete)).toBe(false);
    expect(writeField(c, 'vehicle', 1)).toBe(false);
    expect(c).toEqual(base);
    expect(writeField(c, 'seed', 1)).toBe(false);
    c.seed = 4;
    expect(writeField(c, 'seed', 5)).toBe(true);
    expect(c.seed).toBe(5);
  });

  it('loads both values as one undo step; undo restores them', () => {
    const store = new ConfigStore(base);
    const r = loadCell(store, { field: 'controller.lambda_per_s', value: 300 }, { field: 'controller.k_i[0]', value: 7e-6 }, complete);
    expect(r).toEqual({ written: ['controller.lambda_per_s', 'controller.k_i[0]'], skipped: [] });
    expect(store.config.controller).toMatchObject({ lambda_per_s: 300, k_i: [7e-6, 1e-5, 2e-5] });
    expect(store.canUndo).toBe(true);
    expect(store.undo()).toBe(true);
    expect(store.config).toEqual(base);
    expect(store.canUndo).toBe(false);
    expect(store.redo()).toBe(true);
    expect(store.config.controller).toMatchObject({ lambda_per_s: 300 });
  });

  it('loads the field it can and names the one it cannot (the inertia scale)', () => {
    const store = new ConfigStore(base);
    const r = loadCell(store, { field: 'maneuver.segments[0].omega_max_rad_s', value: 30 }, { field: 'vehicle.inertia_scale', value: 2 }, complete);
    expect(r).toEqual({ written: ['maneuver.segments[0].omega_max_rad_s'], skipped: ['vehicle.inertia_scale'] });
    expect(store.config.maneuver.segments[0]!.omega_max_rad_s).toBe(30);
    expect(store.config.vehicle).toBe('crazyflie2');
    store.undo();
    expect(store.config).toEqual(base);
  });

  it('skips a field the server calls unwritable', () => {
    const store = new ConfigStore(base);
    const r = loadCell(store, { field: 'maneuver.segments[0].omega_max_rad_s', value: 30, writable: false }, { field: 'controller.lambda_per_s', value: 90, writable: true }, complete);
    expect(r).toEqual({ written: ['controller.lambda_per_s'], skipped: ['maneuver.segments[0].omega_max_rad_s'] });
    expect(store.config.maneuver.segments[0]!.omega_max_rad_s).toBe(25);
    expect(store.config.controller).toMatchObject({ lambda_per_s: 90 });
  });

  it('changes nothing when neither field can be written', () => {
    const store = new ConfigStore(base);
    expect(loadCell(store, { field: 'controller.k_i[0]', value: 1 }, { field: 'vehicle.inertia_scale', value: 2 })).toEqual({ written: [], skipped: ['controller.k_i[0]', 'vehicle.inertia_scale'] });
    expect(store.config).toEqual(base);
    expect(store.canUndo).toBe(false);
  });
});
