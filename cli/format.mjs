// Human-readable text for `chairfit chair` (the --json output is the report itself).
const cm = (m) => (m == null ? 'none' : `${(m * 100).toFixed(1)} cm`);
const deg = (d) => (d == null ? 'none (no backrest)' : `${(Math.abs(d) < 0.05 ? 0 : d).toFixed(1)} deg`);
const above = (m) => (m == null ? 'none' : `${cm(m)} above the seat`);

function facing(f) {
  const names = [['+X', [1, 0, 0]], ['-X', [-1, 0, 0]], ['+Z', [0, 0, 1]], ['-Z', [0, 0, -1]]];
  for (const [n, v] of names) if (f[0] * v[0] + f[2] * v[2] > 0.999) return n;
  return `(${f.map((x) => x.toFixed(2)).join(', ')})`;
}

export function formatChairReport(r) {
  const lines = [];
  const n = r.seats.length;
  lines.push(`${r.file}: ${n} seat${n === 1 ? '' : 's'}, parts labelled from ${r.labelsFrom}, sitter faces ${facing(r.forward)}`);
  lines.push(`  size ${r.size_m.map((v) => v.toFixed(2)).join(' x ')} m, ${r.triangles} triangles, ${r.upholstered ? 'upholstered' : 'not upholstered'}`);
  if (r.scale && r.scale.from !== 'as-drawn')
    lines.push(`  scaled by ${r.scale.factor} (${r.scale.from}): the seat is ${cm(r.scale.seatHeightAsDrawn_m)} high as drawn`);
  r.seats.forEach((s, i) => {
    const p = s.designParameters;
    lines.push(`  seat ${i + 1} centred at (${s.centre.map((v) => v.toFixed(2)).join(', ')}) m`);
    lines.push(`    seat height       ${cm(p.seatHeight_m)}`);
    lines.push(`    seat width        ${cm(p.seatWidth_m)}`);
    lines.push(`    seat depth        ${cm(p.seatDepth_m)}`);
    lines.push(`    seat-pan angle    ${deg(p.seatAngle_deg)}`);
    lines.push(`    seat-to-back      ${deg(p.seatToBackAngle_deg)}`);
    lines.push(`    backrest top      ${above(p.backrestTop_m)}`);
    lines.push(`    lumbar point      ${above(p.lumbarHeight_m)}`);
    lines.push(`    armrest height    ${above(p.armrestHeight_m)}`);
  });
  lines.push(`  triangles: seat ${r.parts.seat}, back ${r.parts.back}, arm ${r.parts.arm}, other ${r.parts.other}`);
  for (const w of r.warnings)
    lines.push(`  warning (${w.code}): ${w.suggestedFactor ? `${w.message.replace(/\.$/, '')}; suggested scale factor ${w.suggestedFactor} (--scale auto)` : w.message}`);
  return lines.join('\n') + '\n';
}

export function formatAvatarReport(r, glbPath) {
  const a = r.anthropometry;
  const lines = [`${r.source} body: ${r.vertices} vertices, ${r.triangles} triangles${glbPath ? `, written to ${glbPath}` : ''}`];
  const rows = [
    ['stature', a.stature_m], ['sitting height', a.sittingHeight_m], ['popliteal height', a.poplitealHeight_m],
    ['buttock-popliteal length', a.buttockPoplitealLength_m], ['hip breadth (sitting)', a.hipBreadthSitting_m],
    ['elbow rest height', a.sittingElbowHeight_m], ['shoulder breadth', a.shoulderBreadth_m], ['knee height', a.kneeHeight_m],
    ['thigh thickness', a.thighThickness_m], ['lumbar height', a.lumbarHeight_m],
  ];
  for (const [name, v] of rows) lines.push(`  ${name.padEnd(26)} ${cm(v)}`);
  lines.push(`  ${'mass'.padEnd(26)} ${a.mass_kg.toFixed(1)} kg (${a.massFrom})`);
  for (const w of r.warnings) lines.push(`  warning: ${w}`);
  return lines.join('\n') + '\n';
}

/** Text form of `chairfit fit`: where the body sits, its angles, contacts and the solver's figures. */
export function formatFitReport(r, glbPath) {
  const p = r.pose;
  const a = p.angles_deg;
  const c = p.contacts_m2;
  const cm2 = (v) => `${(v * 1e4).toFixed(0)} cm2`;
  const s = p.support;
  const lines = [
    `${r.chair.file}, seat ${p.seat}: ${r.avatar.source} body, stature ${(r.avatar.anthropometry.stature_m * 100).toFixed(1)} cm` +
      (r.chair.scale && r.chair.scale.from !== 'as-drawn' ? `; chair scaled by ${r.chair.scale.factor} (${r.chair.scale.from})` : ''),
    `  knees ${a.l_knee.toFixed(0)} / ${a.r_knee.toFixed(0)} deg, hips ${a.l_hipFlexion.toFixed(0)} / ${a.r_hipFlexion.toFixed(0)} deg, ` +
      `elbows ${a.l_elbow.toFixed(0)} / ${a.r_elbow.toFixed(0)} deg, trunk recline ${a.trunkRecline.toFixed(0)} deg, thigh spread ${a.thighSpread.toFixed(0)} deg`,
    `  contact: buttocks-seat ${cm2(c['buttocks-seat'])}, thighs-seat ${cm2(c['thighs-seat'])}, back-backrest ${cm2(c['back-backrest'])}, ` +
      `feet-floor ${cm2(c['feet-floor'])}, forearms-armrest ${cm2(c['forearms-armrest'])}`,
    `  ${s.feetOnFloor ? (s.feetOnFootrest ? 'feet on the footrest' : 'feet on the floor') : 'feet do not reach the floor'}; ` +
      `${s.backOnBackrest ? 'back on the backrest' : 'back free'}; ${s.forearmsOnArmrests ? 'forearms on the armrests' : s.handsOnThighs ? 'hands on the thighs' : 'arms free'}`,
    `  deepest penetration ${(p.maxPenetration_m * 1000).toFixed(1)} mm; energy ${p.energy.total.toExponential(2)}; ` +
      `${p.iterations} iterations, ${p.converged ? 'converged' : 'NOT converged'}; ${r.timings_ms.total.toFixed(0)} ms`,
  ];
  if (r.setting?.range_m) {
    const cm = (m) => (m * 100).toFixed(1);
    lines.push(`  adjustable seat ${cm(r.setting.range_m[0])}-${cm(r.setting.range_m[1])} cm, rated at ${cm(r.setting.seatHeight_m)} cm: ` +
      'the setting best for this body (popliteal height + shoe, Parcells et al. 1999)');
  }
  if (r.scores) lines.push(...scoreLines(r.scores));
  if (glbPath) lines.push(`  posed body written to ${glbPath}`);
  return lines.join('\n') + '\n';
}

/** The rating in a few lines: E and its terms, why the verdict is limited, then each checklist sentence. */
function scoreLines(s) {
  const f = (v) => Math.round(v);
  const lines = [`  score ${f(s.total)} (${s.verdict}): position ${f(s.position)}, pressure ${f(s.pressure)}, support ${f(s.support)}`];
  for (const l of s.limits ?? []) lines.push(`    ${l.message}`);
  for (const i of s.checklist ?? []) lines.push(`    ${i.score >= 20 ? 'good' : i.score > 0 ? 'fair' : 'poor'}  ${i.message}`);
  return lines;
}
