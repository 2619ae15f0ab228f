// Busy indicators: a request answered faster than this shows no text, so a
// 5 ms run does not flash "simulating…" (and repaint the page) per edit.
// Elements carry `data-busy` at once, for scripts and tests.

/** Delay before a busy text appears, ms. */
export const BUSY_DELAY_MS = 150;

/**
 * A busy indicator on `el`: `data-busy` follows `set(b)` at once, `show(on)`
 * only after BUSY_DELAY_MS of being busy (and at once when it ends).
 */
export function delayedBusy(el: Element, show: (on: boolean) => void): (busy: boolean) => void {
  let timer: ReturnType<typeof setTimeout> | undefined;
  return (busy) => {
    clearTimeout(timer);
    el.toggleAttribute('data-busy', busy);
    if (!busy) show(false);
    else timer = setTimeout(() => show(true), BUSY_DELAY_MS);
  };
}
