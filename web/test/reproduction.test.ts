import { describe, expect, it } from 'vitest';
import { orderingSummary, reproductionCells } from '../src/state/reproduction';
import type { Reproduction, ReproductionRow } from '../src/api/types';

/** Rows as GET /api/reproduce answers them (server/analysis/src/reproduction). */
const row = (o: Partial<ReproductionRow>): ReproductionRow => ({
  id: 'ch4.triple.linear',
  model_ref: 'MODEL.md §6, Chapter 4.3 (Fig. 4.6a)',
  quantity: 'triple flip PFM ρ (4.48), linear controller',
  unit: 'rad',
  conditions: 'preset triple-flip (Crazyflie 2.0), rotor plant, real sensors',
  ours: 0.57638,
  ours_kind: 'simulation',
  seed: 0.9391,
  seed_kind: 'flight experiment',
  ratio: 0.57638 / 0.9391,
  ordering: 'reference',
  ordering_basis: '—',
  ...o,
});

describe('reproduction table', () => {
  it('shows both numbers with their unit and the labels the server gives', () => {
    const c = reproductionCells(row({}));
    expect(c.ours).toBe('0.5764 rad');
    expect(c.seed).toBe('0.9391 rad');
    expect(c.ratio).toBe('0.6138');
    expect(c.oursKind).toBe('simulation');
    expect(c.seedKind).toBe('flight experiment');
    expect(c.modelRef).toContain('MODEL.md §6');
  });
  it('writes a dash for a figure the seed states without a number, and no unit for a ratio of 1', () => {
    const c = reproductionCells(row({ seed: null, ratio: null, unit: '1', ours: -0.42, ordering: 'holds', seed_kind: 'simulation' }));
    expect(c.seed).toBe('—');
    expect(c.ratio).toBe('—');
    expect(c.ours).toBe('-0.42');
    expect(c.ordering).toBe('holds');
  });
  it('counts the orderings', () => {
    const t: Reproduction = {
      runs: 2,
      definitions: [],
      rows: [row({}), row({ id: 'b', ordering: 'holds' }), row({ id: 'c', ordering: 'fails' }), row({ id: 'd', ordering: 'holds' }), row({ id: 'e', ordering: 'undecided' })],
    };
    expect(orderingSummary(t)).toBe('2 orderings hold, 1 fail, 1 undecided, of 5 figures (1 references or inputs)');
  });
});
