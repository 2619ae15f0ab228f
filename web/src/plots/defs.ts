// Content: which plots the results view shows, built from column names of
// server/sim/src/run.rs. The chart engine (chart.ts) knows nothing of these.

export type Palette = Record<'b1' | 'b2' | 'b3' | 'ref' | 'bound' | 'r1' | 'r2' | 'r3' | 'r4' | 'ghost' | 'text' | 'grid' | 'ground' | 'sat', string> & {
  pins: string[];
  phase: Record<'climb' | 'maneuver' | 'dr1' | 'dr2', string>;
};

/** Okabe–Ito, readable with the common colour-vision deficiencies. */
export const OKABE_ITO = {
  orange: '#E69F00',
  sky: '#56B4E9',
  green: '#009E73',
  yellow: '#F0E442',
  blue: '#0072B2',
  vermillion: '#D55E00',
  purple: '#CC79A7',
  black: '#000000',
};

export function palette(dark: boolean): Palette {
  const o = OKABE_ITO;
  return {
    b1: dark ? o.sky : o.blue,
    b2: o.vermillion,
    b3: o.green,
    ref: dark ? '#f2f2f2' : '#1a1a1a',
    bound: o.purple,
    r1: o.orange,
    r2: dark ? o.sky : o.blue,
    r3: o.green,
    r4: o.purple,
    ghost: dark ? 'rgba(200,200,200,0.45)' : 'rgba(90,90,90,0.45)',
    text: dark ? '#e6e6e6' : '#1a1a1a',
    grid: dark ? 'rgba(255,255,255,0.09)' : 'rgba(0,0,0,0.08)',
    ground: dark ? 'rgba(160,120,80,0.35)' : 'rgba(140,100,60,0.25)',
    sat: o.vermillion,
    pins: [o.orange, dark ? o.sky : o.blue, o.green, o.purple, o.vermillion, dark ? o.yellow : '#8a7a00'],
    phase: {
      climb: 'rgba(86,180,233,0.13)',
      maneuver: 'rgba(230,159,0,0.15)',
      dr1: 'rgba(204,121,167,0.17)',
      dr2: 'rgba(0,158,115,0.10)',
    },
  };
}

export interface SeriesDef {
  /** Column name in the run. */
  col: string;
  label: string;
  color: keyof Omit<Palette, 'pins' | 'phase'>;
  dash?: number[];
  /** Multiply the column by this (rad → deg). */
  scale?: number;
  /** Drawn for the ghost and pinned runs too. */
  overlay?: boolean;
}

export interface PlotDef {
  id: string;
  title: string;
  unit: string;
  series: SeriesDef[];
  /** Shade y < 0 as the ground. */
  ground?: boolean;
  /** Columns `rotorN_saturated` marked along the bottom. */
  saturation?: boolean;
  /** A curve of the certificate's envelope (POST /api/certify, a bound) drawn when certified. */
  bound?: { key: 'e_omega_bound_rad_s' | 'attitude_bound_rad'; label: string; scale?: number };
}

/** Legend of the certificate's curves (the server sends the same text). */
export const BOUND_LEGEND = 'bound (Prop. 2.5)';

const DEG = 180 / Math.PI;

export const PLOTS: PlotDef[] = [
  ...(['b1', 'b2', 'b3'] as const).map(
    (a): PlotDef => ({
      id: `omega_${a}`,
      title: `ω and ω_d about ${a}`,
      unit: 'rad/s',
      series: [
        { col: `omega_${a}_rad_s`, label: `ω_${a}`, color: a, overlay: true },
        { col: `omega_d_${a}_rad_s`, label: `ω_d,${a}`, color: 'ref', dash: [6, 4] },
      ],
    }),
  ),
  {
    id: 'e_omega',
    title: '|e_ω| = |ω − ω_d|',
    unit: 'rad/s',
    series: [{ col: 'e_omega_norm_rad_s', label: '|e_ω|', color: 'b2', overlay: true }],
    bound: { key: 'e_omega_bound_rad_s', label: `|e_ω| ${BOUND_LEGEND} (2.63)` },
  },
  {
    id: 'theta',
    title: 'attitude error Θ to the ideal frame (2.70)',
    unit: 'deg',
    series: [{ col: 'attitude_error_rad', label: 'Θ', color: 'b1', scale: DEG, overlay: true }],
    bound: { key: 'attitude_bound_rad', label: `Θ ${BOUND_LEGEND} (2.72)`, scale: DEG },
  },
  {
    id: 'flip',
    title: 'flip angle θ_g',
    unit: 'deg',
    series: [{ col: 'flip_angle_rad', label: 'θ_g', color: 'b1', scale: DEG, overlay: true }],
  },
  {
    id: 'altitude',
    title: 'altitude (ground at 0)',
    unit: 'm',
    ground: true,
    series: [{ col: 'pos_n3_m', label: 'altitude', color: 'b3', overlay: true }],
  },
  {
    id: 'torque',
    title: 'torque: commanded (dashed) vs applied',
    unit: 'N·m',
    series: (['b1', 'b2', 'b3'] as const).flatMap((a): SeriesDef[] => [
      { col: `tau_cmd_${a}_nm`, label: `τ_cmd,${a}`, color: a, dash: [5, 4] },
      { col: `tau_applied_${a}_nm`, label: `τ_${a}`, color: a, overlay: true },
    ]),
  },
  {
    id: 'rotors',
    title: 'rotor thrust (saturation marked below)',
    unit: 'N',
    saturation: true,
    series: ([1, 2, 3, 4] as const).map(
      (i): SeriesDef => ({ col: `rotor${i}_thrust_n`, label: `T${i}`, color: `r${i}`, overlay: true }),
    ),
  },
];
