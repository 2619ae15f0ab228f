// The reproduction page's table (GET /api/reproduce): every MODEL.md §6
// figure of the seed next to ours. The server computes every number and
// says what each is (flight experiment, simulation, vehicle data, model
// input); this module only formats the cells.

import type { Reproduction, ReproductionRow } from '../api/types';
import { fmtNum } from './diff';

export interface ReproductionCells {
  id: string;
  modelRef: string;
  quantity: string;
  ours: string;
  oursKind: string;
  seed: string;
  seedKind: string;
  ratio: string;
  ordering: string;
  basis: string;
  conditions: string;
}

function cell(x: number | null | undefined): string {
  return x === null || x === undefined ? '—' : fmtNum(x, 4);
}

/** The cells of one row, with the unit next to both numbers. */
export function reproductionCells(r: ReproductionRow): ReproductionCells {
  const unit = r.unit === '1' ? '' : ` ${r.unit}`;
  return {
    id: r.id,
    modelRef: r.model_ref,
    quantity: r.quantity,
    ours: r.ours === null || r.ours === undefined ? '—' : `${cell(r.ours)}${unit}`,
    oursKind: r.ours_kind,
    seed: r.seed === null || r.seed === undefined ? '—' : `${cell(r.seed)}${unit}`,
    seedKind: r.seed_kind,
    ratio: cell(r.ratio),
    ordering: r.ordering,
    basis: r.ordering_basis,
    conditions: r.conditions,
  };
}

/** "n hold, m fail, k undecided of N rows" */
export function orderingSummary(t: Reproduction): string {
  const n = (o: string) => t.rows.filter((r) => r.ordering === o).length;
  return `${n('holds')} orderings hold, ${n('fails')} fail, ${n('undecided')} undecided, of ${t.rows.length} figures (${n('reference')} references or inputs)`;
}
