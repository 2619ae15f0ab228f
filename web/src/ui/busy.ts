// Busy indicators: a request answered faster than this shows no text, so a
// 5 ms run does not flash "simulating…" (and repaint the page) per edit.
// Elements carry `data-busy` at once, for scripts and tests.

/** Delay before a busy text appears, ms. */
export const BUSY_DELAY_MS = 150;
