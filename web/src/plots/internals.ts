// Plots of the aerobatic controller's internal signals (the seed's
// Figs. 4.7, 4.10, 4.11): filtered true vs estimated torque, â(t), b̂(t),
// θ̂(t) and the estimation error, chosen from the names the controller
// exposes (docs/API.md `internals`). Pure data shaping; no physics here.

import type { RunInternals } from '../api/types';
import type { Palette } from './defs';
import type { Table } from './data';

type Color = keyof Omit<Palette, 'pins' | 'phase'>;

export interface InternalSeries {
  name: string;
  label: string;
  color: Color;
  dash?: number[];
}

export interface InternalPlot {
  id: string;
  title: string;
  unit: string;
  series: InternalSeries[];
}

const AXES = ['b1', 'b2', 'b3'] as const;
export type AxisName = (typeof AXES)[number];

/** The axis whose ω_d reaches the largest magnitude (the flip axis). */
export function flipAxis(columns: Record<string, ArrayLike<number>>): AxisName {
  let best: AxisName = 'b1';
  let peak = -1;
  for (const a of AXES) {
    const c = columns[`omega_d_${a}_rad_s`] ?? [];
    let m = 0;
    for (let i = 0; i < c.length; i++) m = Math.max(m, Math.abs(c[i]!));
    if (m > peak) {
      peak = m;
      best = a;
    }
  }
  return best;
}

/** The plots this controller's internals support, for axis `axis` (θ̂ and the torques). */
export function internalPlots(names: readonly string[], axis: AxisName): InternalPlot[] {
  const has = (n: string): boolean => names.includes(n);
  const out: InternalPlot[] = [];
  const tf = `tau_f_${axis}_nm`;
  const tfh = `tau_f_hat_${axis}_nm`;
  if (has(tf) && has(tfh)) {
    out.push({
      id: 'int_torque',
      title: `filtered torque about ${axis}: true τ_f (4.34) vs estimated`,
      unit: 'N·m',
      series: [
        { name: tf, label: 'τ_f (from the gyro)', color: 'b1' },
        { name: tfh, label: 'τ̂_f (model 4.46)', color: 'ref', dash: [6, 4] },
      ],
    });
  } else if (has(`tau_${axis}_nm`)) {
    const s: InternalSeries[] = [{ name: `tau_${axis}_nm`, label: 'τ (observer)', color: 'b1' }];
    out.push({ id: 'int_torque', title: `torque about ${axis} from the observer`, unit: 'N·m', series: s });
  } else if (has(`tau_hat_${axis}_nm`)) {
    out.push({
      id: 'int_torque',
      title: `model torque τ̂ about ${axis}`,
      unit: 'N·m',
      series: [{ name: `tau_hat_${axis}_nm`, label: 'τ̂ (nominal lag model)', color: 'b1' }],
    });
  }
  for (const [key, sym] of [
    ['a_hat', 'â'],
    ['b_hat', 'b̂'],
  ] as const) {
    const s = AXES.filter((a) => has(`${key}_${a}_per_s`)).map((a): InternalSeries => ({ name: `${key}_${a}_per_s`, label: `${sym}_${a}`, color: a }));
    if (s.length) out.push({ id: `int_${key}`, title: `${sym}(t)`, unit: '1/s', series: s });
  }
  const th = (q: number): string => `theta${q}_${axis}`;
  if ([1, 4].every((q) => has(th(q)))) {
    out.push({
      id: 'int_theta_const',
      title: `θ̂1, θ̂4 about ${axis} (constant terms of a, b)`,
      unit: '1/s',
      series: [
        { name: th(1), label: 'θ̂1', color: 'b1' },
        { name: th(4), label: 'θ̂4', color: 'b2', dash: [6, 4] },
      ],
    });
  }
  if ([2, 3, 5, 6].every((q) => has(th(q)))) {
    out.push({
      id: 'int_theta_var',
      title: `θ̂2, θ̂5 (1/rad) and θ̂3, θ̂6 (s/rad) about ${axis}`,
      unit: '',
      series: [
        { name: th(2), label: 'θ̂2', color: 'b1' },
        { name: th(5), label: 'θ̂5', color: 'b2', dash: [6, 4] },
        { name: th(3), label: 'θ̂3', color: 'b3' },
        { name: th(6), label: 'θ̂6', color: 'r4', dash: [6, 4] },
      ],
    });
  }
  const errs: [string, string, string][] = [
    [`eps_${axis}`, 'ε (4.41)', ''],
    [`eps_${axis}_nm`, 'ε (5.46)', 'N·m'],
    [`z_${axis}_nm`, 'z = τ − τ_a', 'N·m'],
  ];
  for (const [n, label, unit] of errs) {
    if (has(n)) {
      out.push({ id: 'int_eps', title: `${label} about ${axis}`, unit, series: [{ name: n, label, color: 'b2' }] });
      break;
    }
  }
  return out;
}

/** The table of one plot from the internals (missing names give zeros). */
export function internalTable(int: RunInternals, plot: InternalPlot): Table {
  const n = int.t_s.length;
  return {
    x: int.t_s,
    ys: plot.series.map((s) => {
      const k = int.names.indexOf(s.name);
      return k >= 0 ? (int.values[k] ?? []) : new Array<number>(n).fill(0);
    }),
  };
}
