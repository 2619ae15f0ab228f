// Slider ↔ value mapping, linear or logarithmic. Sliders run 0..STEPS.

export const STEPS = 1000;

/** Lower end used by a log slider whose range starts at or below 0. */
export function logFloor(min: number, max: number): number {
  return min > 0 ? min : max * 1e-4;
}

export function sliderToValue(s: number, min: number, max: number, log: boolean): number {
  const f = Math.min(1, Math.max(0, s / STEPS));
  if (!log) return min + f * (max - min);
  const lo = logFloor(min, max);
  return lo * Math.pow(max / lo, f);
}

export function valueToSlider(v: number, min: number, max: number, log: boolean): number {
  if (!Number.isFinite(v)) return 0;
  if (!log) return max === min ? 0 : Math.round(((v - min) / (max - min)) * STEPS);
  const lo = logFloor(min, max);
  if (v <= lo) return 0;
  return Math.round(Math.min(1, Math.log(v / lo) / Math.log(max / lo)) * STEPS);
}

/** Rounds a slider-made value to 4 significant digits, so configs stay readable. */
export function tidy(v: number): number {
  if (v === 0 || !Number.isFinite(v)) return v;
  return Number(v.toPrecision(4));
}
