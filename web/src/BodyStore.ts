// The saved bodies in localStorage: several named bodies ("Me", "Partner", ...), which one is selected, and
// the unit system. One JSON value under STORAGE_KEY; anything unreadable in it is dropped, not trusted.
// Without storage (private browsing, blocked cookies) the bodies live for the visit only.
import { SUGGESTED_BODIES, cleanName, sanitiseProfile, type BodyProfile, type BodyValues } from './bodyProfile';
import type { UnitSystem } from './units';

export const STORAGE_KEY = 'chairfit.bodies';

interface Stored {
  version: 1;
  selected: string;
  units: UnitSystem;
  bodies: BodyProfile[];
}

/** The part of the Storage interface used (so tests can pass a Map-backed fake). */
export type StorageLike = Pick<Storage, 'getItem' | 'setItem'>;

function defaultStorage(): StorageLike | null {
  try {
    const s = globalThis.localStorage;
    if (!s) return null;
    const probe = `${STORAGE_KEY}.probe`;
    s.setItem(probe, '1');
    s.removeItem(probe);
    return s;
  } catch {
    return null;
  }
}

let idCounter = 0;
function newId(): string {
  idCounter++;
  const rand = Math.floor(Math.random() * 0xffffff).toString(36);
  return `b${Date.now().toString(36)}${idCounter.toString(36)}${rand}`;
}

export class BodyStore {
  private state: Stored;
  /** false when nothing can be saved (no storage, or it refused the write) */
  persistent: boolean;
  private readonly storage: StorageLike | null;

  constructor(storage: StorageLike | null = defaultStorage(), private readonly defaultUnits: UnitSystem = 'metric') {
    this.storage = storage;
    this.persistent = storage !== null;
    this.state = this.read() ?? { version: 1, selected: '', units: defaultUnits, bodies: [] };
    if (this.state.bodies.length === 0) {
      const first = { ...SUGGESTED_BODIES[0], measurements: {}, id: newId() };
      this.state.bodies.push(first);
      this.state.selected = first.id;
    }
    if (!this.state.bodies.some((b) => b.id === this.state.selected)) this.state.selected = this.state.bodies[0].id;
  }

  get bodies(): readonly BodyProfile[] {
    return this.state.bodies;
  }

  get selected(): BodyProfile {
    return this.state.bodies.find((b) => b.id === this.state.selected) ?? this.state.bodies[0];
  }

  get units(): UnitSystem {
    return this.state.units;
  }

  set units(units: UnitSystem) {
    this.state.units = units;
    this.save();
  }

  select(id: string): BodyProfile {
    if (this.state.bodies.some((b) => b.id === id)) {
      this.state.selected = id;
      this.save();
    }
    return this.selected;
  }

  /**
   * Adds a body and selects it: the next suggested one ("Partner") when its name is free, otherwise a
   * copy of the selected body's numbers named "Person N".
   */
  add(name?: string): BodyProfile {
    const names = new Set(this.state.bodies.map((b) => b.name));
    const suggestion = SUGGESTED_BODIES.find((s) => !names.has(s.name));
    let profile: BodyProfile;
    if (suggestion && name === undefined) {
      profile = { ...suggestion, measurements: {}, id: newId() };
    } else {
      let n = this.state.bodies.length + 1;
      while (names.has(`Person ${n}`)) n++;
      const from = this.selected;
      profile = { ...from, measurements: { ...from.measurements }, id: newId(), name: cleanName(name ?? '') || `Person ${n}` };
    }
    this.state.bodies.push(profile);
    this.state.selected = profile.id;
    this.save();
    return profile;
  }

  /** Renames a body; an empty name keeps the old one. Returns the name it has now. */
  rename(id: string, name: string): string {
    const b = this.state.bodies.find((x) => x.id === id);
    if (!b) return '';
    const clean = cleanName(name);
    if (clean) {
      b.name = clean;
      this.save();
    }
    return b.name;
  }

  /** Deletes a body (never the last one) and selects its neighbour. Returns false when it was the last. */
  remove(id: string): boolean {
    const i = this.state.bodies.findIndex((b) => b.id === id);
    if (i < 0 || this.state.bodies.length <= 1) return false;
    this.state.bodies.splice(i, 1);
    if (this.state.selected === id) this.state.selected = this.state.bodies[Math.min(i, this.state.bodies.length - 1)].id;
    this.save();
    return true;
  }

  /** Stores new numbers for a body. */
  update(id: string, values: BodyValues): void {
    const b = this.state.bodies.find((x) => x.id === id);
    if (!b) return;
    b.sex = values.sex;
    b.stature_m = values.stature_m;
    b.mass_kg = values.mass_kg;
    b.age_years = values.age_years;
    b.measurements = { ...values.measurements };
    this.save();
  }

  private read(): Stored | null {
    if (!this.storage) return null;
    let raw: string | null;
    try {
      raw = this.storage.getItem(STORAGE_KEY);
    } catch {
      return null;
    }
    if (!raw) return null;
    try {
      const data = JSON.parse(raw) as Partial<Stored>;
      if (typeof data !== 'object' || data === null || data.version !== 1) return null;
      const bodies = (Array.isArray(data.bodies) ? data.bodies : []).map(sanitiseProfile).filter((b): b is BodyProfile => b !== null);
      const seen = new Set<string>();
      const unique = bodies.filter((b) => !seen.has(b.id) && seen.add(b.id));
      const units: UnitSystem = data.units === 'imperial' || data.units === 'metric' ? data.units : this.defaultUnits;
      return { version: 1, selected: typeof data.selected === 'string' ? data.selected : '', units, bodies: unique };
    } catch {
      return null;
    }
  }

  private save(): void {
    if (!this.storage) return;
    try {
      this.storage.setItem(STORAGE_KEY, JSON.stringify(this.state));
      this.persistent = true;
    } catch {
      this.persistent = false;  // full or refused: keep going in memory
    }
  }
}
