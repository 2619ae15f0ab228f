// The page exposes `window.aerobat` (web/src/main.ts) for these tests.
export {};
declare global {
  interface Window {
    aerobat?: any;
  }
}
