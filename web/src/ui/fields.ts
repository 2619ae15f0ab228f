// Labelled numeric controls (slider + number entry) and the registry that
// puts a server error next to the control of the field it names.

import { h, nextId } from './dom';
import { STEPS, sliderToValue, tidy, valueToSlider } from './scale';

export interface NumberFieldOpts {
  /** Config path, the server's error `field` syntax (e.g. `controller.kp[0]`). */
  path: string;
  label: string;
  unit?: string;
  min?: number;
  max?: number;
  log?: boolean;
  /** The range excludes `min` (the slider's lowest position is one step above it). */
  minExclusive?: boolean;
  /** Whole numbers only (step 1, the slider rounds). */
  integer?: boolean;
  slider?: boolean;
  value: number;
  title?: string;
  /** Called on every change; `final` is true on commit (change event, slider release). */
  onValue(v: number, final: boolean): void;
}

const registry = new Map<string, Set<HTMLElement>>();
/** The outputs showing an error now (clearing touches only these: every run clears). */
const showing = new Set<HTMLElement>();

function register(path: string, out: HTMLElement): void {
  let s = registry.get(path);
  if (!s) registry.set(path, (s = new Set()));
  s.add(out);
}

/** Removes registrations whose elements left the document. */
export function pruneRegistry(): void {
  for (const [k, s] of registry) {
    for (const el of s) if (!el.isConnected) s.delete(el);
    if (s.size === 0) registry.delete(k);
  }
}

/** A server error field as a RunConfig path: requests nest it under `config.` (HTTP, socket) or `patch.` (socket). */
export function configPath(field: string): string {
  return field.replace(/^(config|patch)\./, '');
}

/** The registered path that best matches a server field (exact, else longest prefix either way). */
export function matchField(rawField: string, paths: Iterable<string>): string | undefined {
  const field = configPath(rawField);
  let best: string | undefined;
  for (const p of paths) {
    if (p === field) return p;
    const related = field.startsWith(p + '.') || field.startsWith(p + '[') || p.startsWith(field + '.') || p.startsWith(field + '[');
    if (related && (!best || p.length > best.length)) best = p;
  }
  return best;
}

/** Shows `message` at the control for `field`; false when no control shows that field. */
export function showFieldError(field: string, message: string): boolean {
  pruneRegistry();
  const p = matchField(field, registry.keys());
  if (!p) return false;
  for (const out of registry.get(p) ?? []) {
    showing.add(out);
    out.textContent = message;
    out.hidden = false;
    out.closest('.field')?.querySelectorAll('input').forEach((i) => i.setAttribute('aria-invalid', 'true'));
  }
  return true;
}

export function clearFieldErrors(): void {
  for (const out of showing) {
    out.textContent = '';
    out.hidden = true;
    out.closest('.field')?.querySelectorAll('input').forEach((i) => i.removeAttribute('aria-invalid'));
  }
  showing.clear();
}

/** A labelled number input, with a slider when a range is known. */
export function numberField(o: NumberFieldOpts): HTMLElement {
  const id = nextId('num');
  const errId = `${id}-err`;
  const hasSlider = o.slider !== false && o.min !== undefined && o.max !== undefined;
  const log = Boolean(o.log);
  const num = h('input', {
    id,
    type: 'number',
    step: o.integer ? '1' : 'any',
    value: String(o.value),
    'aria-describedby': errId,
    'data-field': o.path,
    title: o.title,
  });
  const err = h('output.err', { id: errId, role: 'alert', hidden: true });
  register(o.path, err);
  let range: HTMLInputElement | null = null;
  if (hasSlider) {
    range = h('input', {
      type: 'range',
      min: 0,
      max: STEPS,
      step: 1,
      value: String(valueToSlider(o.value, o.min!, o.max!, log)),
      'aria-label': `${o.label} slider${log ? ' (logarithmic)' : ''}`,
      'data-field-slider': o.path,
    });
    range.addEventListener('input', () => {
      let v = tidy(sliderToValue(Number(range!.value), o.min!, o.max!, log));
      if (o.minExclusive && v <= o.min!) v = tidy(sliderToValue(1, o.min!, o.max!, log));
      if (o.integer) v = Math.round(v);
      num.value = String(v);
      o.onValue(v, false);
    });
    range.addEventListener('change', () => o.onValue(Number(num.value), true));
  }
  num.addEventListener('input', () => {
    const v = num.valueAsNumber;
    if (Number.isNaN(v)) return;
    if (range) range.value = String(valueToSlider(v, o.min!, o.max!, log));
    o.onValue(v, false);
  });
  num.addEventListener('change', () => {
    const v = num.valueAsNumber;
    if (!Number.isNaN(v)) o.onValue(v, true);
  });
  const unit = o.unit ? h('span.unit', {}, o.unit) : null;
  const lower = o.minExclusive ? `above ${o.min}` : `${o.min}`;
  const range_ = o.min !== undefined && o.max !== undefined ? `allowed ${o.integer ? 'an integer from ' : ''}${lower} to ${o.max}${o.unit ? ' ' + o.unit : ''}` : '';
  return h(
    'div.field',
    { title: [o.title, range_].filter(Boolean).join(' — ') || null },
    h('label', { for: id }, o.label, range_ ? h('span.range', {}, ` ${o.minExclusive ? '> ' : ''}${o.min} … ${o.max}${log ? ', log' : ''}`) : null),
    h('div.field-row', {}, range, num, unit),
    err,
  );
}

/** A labelled select (`title` on the select and on each option: their docs). */
export function selectField(
  path: string,
  label: string,
  options: { value: string; label: string; title?: string }[],
  value: string,
  onChange: (v: string) => void,
  title?: string,
): HTMLElement {
  const id = nextId('sel');
  const errId = `${id}-err`;
  const sel = h(
    'select',
    { id, 'data-field': path, 'aria-describedby': errId, title: title || null },
    options.map((o) => h('option', { value: o.value, selected: o.value === value, title: o.title || null }, o.label)),
  );
  sel.addEventListener('change', () => onChange(sel.value));
  const err = h('output.err', { id: errId, role: 'alert', hidden: true });
  register(path, err);
  return h('div.field', {}, h('label', { for: id }, label), sel, err);
}

/** A labelled checkbox. */
export function flagField(path: string, label: string, value: boolean, onChange: (v: boolean) => void, title?: string): HTMLElement {
  const id = nextId('flag');
  const errId = `${id}-err`;
  const box = h('input', { type: 'checkbox', id, checked: value, 'data-field': path, 'aria-describedby': errId });
  box.addEventListener('change', () => onChange(box.checked));
  const err = h('output.err', { id: errId, role: 'alert', hidden: true });
  register(path, err);
  return h('div.field', { title: title || null }, h('label.inline', { for: id }, box, ` ${label}`), err);
}
