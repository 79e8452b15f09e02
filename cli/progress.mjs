// Progress of a long run on stderr, only when stderr is a terminal: count, rate and time left on one line
// rewritten in place (at most five times a second), and a summary line at the end.
export class Progress {
  constructor(total, { skipped = 0, stream = process.stderr, label = 'jobs', one = label.replace(/s\b/, '') } = {}) {
    this.one = one;
    this.total = total;
    this.skipped = skipped;
    this.stream = stream;
    this.label = label;
    this.done = 0;
    this.failed = 0;
    this.t0 = Date.now();
    this.shownAt = 0;
    this.enabled = Boolean(stream.isTTY);
  }

  tick(ok = true) {
    ++this.done;
    if (!ok) ++this.failed;
    if (!this.enabled) return;
    const now = Date.now();
    if (now - this.shownAt < 200 && this.done < this.total) return;
    this.shownAt = now;
    this.stream.write(`\r\x1b[K${this.line(now)}`);
  }

  line(now = Date.now()) {
    const s = (now - this.t0) / 1000;
    const rate = s > 0 ? this.done / s : 0;
    const left = rate > 0 ? (this.total - this.done) / rate : NaN;
    const count = Number.isFinite(this.total) ? `${this.done}/${this.total}` : `${this.done}`;
    const rateText = rate >= 1 ? `${rate.toFixed(1)}/s` : `${(rate * 60).toFixed(1)}/min`;
    const tail = !Number.isFinite(this.total) ? '' : `, ${Number.isFinite(left) ? `${duration(left)} left` : 'starting'}`;
    return `${count} ${this.done === 1 && !Number.isFinite(this.total) ? this.one : this.label}${this.failed ? ` (${this.failed} failed)` : ''}, ${rateText}${tail}`;
  }

  end() {
    if (!this.enabled) return;
    const s = (Date.now() - this.t0) / 1000;
    this.stream.write(`\r\x1b[K${this.done} ${this.done === 1 ? this.one : this.label} in ${duration(s)}${this.failed ? `, ${this.failed} failed` : ''}` +
      `${this.skipped ? `, ${this.skipped} skipped (already done or in another shard)` : ''}\n`);
  }
}

function duration(s) {
  if (s < 90) return `${Math.round(s)} s`;
  if (s < 5400) return `${Math.round(s / 60)} min`;
  return `${(s / 3600).toFixed(1)} h`;
}
