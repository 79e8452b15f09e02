// The saved bodies in a fake localStorage: defaults, add/rename/delete/select, units, persistence across
// instances (a reload), and storage that is corrupt, missing or full.
import { describe, expect, it } from 'vitest';
import { BodyStore, STORAGE_KEY, type StorageLike } from '../../web/src/BodyStore';

class MemoryStorage implements StorageLike {
  readonly data = new Map<string, string>();
  full = false;
  getItem(k: string): string | null { return this.data.get(k) ?? null; }
  setItem(k: string, v: string): void { if (this.full) throw new Error('QuotaExceededError'); this.data.set(k, v); }
}

describe('BodyStore', () => {
  it('starts with one body named "Me", selected, in the default units', () => {
    const s = new BodyStore(new MemoryStorage(), 'imperial');
    expect(s.bodies.map((b) => b.name)).toEqual(['Me']);
    expect(s.selected.name).toBe('Me');
    expect(s.units).toBe('imperial');
  });

  it('adds "Partner" next, then numbered copies; renames; deletes all but the last', () => {
    const s = new BodyStore(new MemoryStorage());
    const partner = s.add();
    expect(partner.name).toBe('Partner');
    expect(s.selected.id).toBe(partner.id);
    expect(partner.sex).toBe('male');
    const third = s.add();
    expect(third.name).toBe('Person 3');
    expect(third.stature_m).toBe(partner.stature_m);  // a copy of the selected body's numbers
    expect(s.rename(third.id, '  Grandma  ')).toBe('Grandma');
    expect(s.rename(third.id, '   ')).toBe('Grandma');
    expect(new Set(s.bodies.map((b) => b.id)).size).toBe(3);
    expect(s.remove(third.id)).toBe(true);
    expect(s.selected.id).toBe(partner.id);
    expect(s.remove(partner.id)).toBe(true);
    expect(s.remove(s.bodies[0].id)).toBe(false);
    expect(s.bodies).toHaveLength(1);
  });

  it('keeps bodies, selection and units across a reload', () => {
    const storage = new MemoryStorage();
    const s = new BodyStore(storage);
    s.update(s.selected.id, { sex: 'male', stature_m: 1.9, mass_kg: 95, age_years: 44, measurements: { poplitealHeight_m: 0.5 } });
    const p = s.add();
    s.units = 'imperial';
    s.select(s.bodies[0].id);
    const again = new BodyStore(storage);
    expect(again.bodies.map((b) => b.name)).toEqual(['Me', 'Partner']);
    expect(again.selected).toEqual(s.bodies[0]);
    expect(again.selected.measurements).toEqual({ poplitealHeight_m: 0.5 });
    expect(again.units).toBe('imperial');
    expect(again.bodies[1].id).toBe(p.id);
    expect(JSON.parse(storage.getItem(STORAGE_KEY)!).version).toBe(1);
  });

  it('ignores corrupt or foreign data, drops bad bodies, and falls back to a selectable body', () => {
    for (const raw of ['{', '"x"', 'null', JSON.stringify({ version: 2, bodies: [] })]) {
      const storage = new MemoryStorage();
      storage.data.set(STORAGE_KEY, raw);
      expect(new BodyStore(storage).bodies.map((b) => b.name), raw).toEqual(['Me']);
    }
    const storage = new MemoryStorage();
    storage.data.set(STORAGE_KEY, JSON.stringify({
      version: 1, selected: 'gone', units: 'furlongs',
      bodies: [{ id: 'a', name: 'A', sex: 'female', stature_m: 1.6, mass_kg: 60, age_years: 30 }, { id: 'b', name: 'B', sex: 'female', stature_m: 9, mass_kg: 60, age_years: 30 },
        { id: 'a', name: 'dup', sex: 'male', stature_m: 1.7, mass_kg: 70, age_years: 30 }],
    }));
    const s = new BodyStore(storage);
    expect(s.bodies.map((b) => b.name)).toEqual(['A']);
    expect(s.selected.id).toBe('a');
    expect(s.units).toBe('metric');
  });

  it('works without storage, and keeps working in memory when the storage is full', () => {
    const none = new BodyStore(null);
    expect(none.persistent).toBe(false);
    none.add();
    expect(none.bodies).toHaveLength(2);
    const storage = new MemoryStorage();
    const s = new BodyStore(storage);
    storage.full = true;
    s.add();
    expect(s.persistent).toBe(false);
    expect(s.bodies).toHaveLength(2);
  });
});
