// The page exposes `window.aerobat` (web/src/main.ts) for these tests.
export {};
declare global {
  interface Window {
    aerobat?: any;
    /** Set by web/src/views/certbadge.ts on every badge update. */
    __aerobatCert?: { seq: number; shownAt: number; state: string };
  }
}
