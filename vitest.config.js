import { defineConfig } from 'vitest/config';

// Two layers: unit tests (the wasm module and the web code loaded in node) and the command line's
// process tests (tests/cli: `chairfit ...` run as a separate process, as a user runs it).
//   vitest run --project unit      vitest run --project cli
export default defineConfig({
  test: {
    environment: 'node',
    testTimeout: 120000,
    hookTimeout: 120000,
    pool: 'forks',
    projects: [
      { extends: true, test: { name: 'unit', include: ['tests/unit/**/*.test.{js,ts}'] } },
      { extends: true, test: { name: 'cli', include: ['tests/cli/**/*.test.{js,ts}'], testTimeout: 600000, hookTimeout: 600000 } },
    ],
  },
});
