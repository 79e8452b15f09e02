// The picture of a fit (web/src/snapshot.ts): its layout for wide and narrow views, the file name, the
// score and verdict as drawn. The drawing itself is looked at in the browser (tests/e2e/share.mjs).
import { describe, expect, it } from 'vitest';
import { SNAPSHOT_MAX_WIDTH, SNAPSHOT_MIN_WIDTH, scoreText, snapshotFileName, snapshotLayout, verdictText } from '../../web/src/snapshot';

describe('snapshotLayout', () => {
  it('keeps the view\'s aspect and puts the band below it', () => {
    const l = snapshotLayout(1200, 900);
    expect(l.width).toBe(1200);
    expect(l.view).toEqual({ x: 0, y: 0, width: 1200, height: 900 });
    expect(l.band.y).toBe(900);
    expect(l.height).toBe(900 + l.band.height);
    expect(l.band.height).toBeGreaterThan(0);
  });

  it('draws a phone\'s narrow view wider, and a huge one no wider than the cap', () => {
    const phone = snapshotLayout(375, 420);
    expect(phone.width).toBe(SNAPSHOT_MIN_WIDTH);
    expect(phone.view.height).toBe(Math.round((420 / 375) * SNAPSHOT_MIN_WIDTH));
    const wall = snapshotLayout(5000, 2500);
    expect(wall.width).toBe(SNAPSHOT_MAX_WIDTH);
    expect(wall.view.height).toBe(SNAPSHOT_MAX_WIDTH / 2);
  });

  it('the band grows with the picture, so the words keep their size relative to it', () => {
    const a = snapshotLayout(800, 600), b = snapshotLayout(1600, 1200);
    expect(b.band.height).toBe(2 * a.band.height);
    expect(b.scale).toBe(2 * a.scale);
  });

  it('without a view (no WebGL) the picture is the caption alone', () => {
    const l = snapshotLayout(null, null);
    expect(l.view.height).toBe(0);
    expect(l.height).toBe(l.band.height);
  });
});

describe('snapshot words', () => {
  it('names the file after the title, in plain letters', () => {
    expect(snapshotFileName('Me on Office chair')).toBe('chairfit-me-on-office-chair.png');
    expect(snapshotFileName('Zoë on Fauteuil «Été»', 'pdf')).toBe('chairfit-zoe-on-fauteuil-ete.pdf');
    expect(snapshotFileName('***')).toBe('chairfit.png');
  });

  it('draws the score as a whole number in 0-100 and a dash without one', () => {
    expect(scoreText(71.6)).toBe('72');
    expect(scoreText(104)).toBe('100');
    expect(scoreText(null)).toBe('–');
    expect(scoreText(Number.NaN)).toBe('–');
    expect(verdictText('good')).toBe('Good');
    expect(verdictText(null)).toBe('');
  });
});
