// The command line to node's conventions: node:util parseArgs (strict) over one option table per command,
// `--flag=value` and `--flag value`, `-h`/`--help`, and an unknown or misspelt flag refused with exit 2,
// naming the nearest flag the command has.
import { parseArgs } from 'node:util';
import { nearest } from '../lib/text.js';

/** Bad usage: exit 2 with one line on stderr. */
export class UsageError extends Error {
  constructor(message) {
    super(message);
    this.name = 'UsageError';
  }
}

export const HELP_OPTION = { help: { type: 'boolean', short: 'h', help: 'this help' } };

/**
 * Parses a command's arguments against its option table ({name: {type: 'string'|'boolean', short?,
 * multiple?, value?: 'NAME shown in help', help}}): strict, positionals allowed only when the command
 * declares them. Returns {values, positionals}; throws UsageError for anything parseArgs refuses.
 */
export function parseCommand(command, argv) {
  const table = { ...command.options, ...HELP_OPTION };
  const options = Object.fromEntries(Object.entries(table).map(([name, o]) => [name, {
    type: o.type, ...(o.short ? { short: o.short } : {}), ...(o.multiple ? { multiple: true } : {}),
  }]));
  let parsed;
  try {
    parsed = parseArgs({ args: argv, options, strict: true, allowPositionals: true });
  } catch (e) {
    throw new UsageError(`${command.name}: ${describeParseError(e, table, argv)}`);
  }
  const { values, positionals } = parsed;
  if (values.help) return { values, positionals, help: true };
  const max = command.positionals?.max ?? 0;
  if (positionals.length > max) {
    const extra = positionals[max];
    throw new UsageError(max === 0
      ? `${command.name}: unexpected argument '${extra}' (this command takes only options; see chairfit ${command.name} --help)`
      : `${command.name}: unexpected argument '${extra}' (at most ${max}; see chairfit ${command.name} --help)`);
  }
  return { values, positionals, help: false };
}

function optionFlags(table) {
  return Object.keys(table).map((n) => `--${n}`);
}

function describeParseError(e, table, argv) {
  const msg = String(e?.message ?? e);
  if (e?.code === 'ERR_PARSE_ARGS_UNKNOWN_OPTION') {
    const flag = (/'([^']+)'/.exec(msg) || [, '?'])[1];
    const bare = flag.replace(/^-+/, '').split('=')[0];
    const guess = nearest(flag.startsWith('--') ? `--${bare}` : bare.length === 1 ? `-${bare}` : `--${bare}`, [
      ...optionFlags(table),
      ...Object.values(table).filter((o) => o.short).map((o) => `-${o.short}`),
    ]);
    return `unknown option ${flag}${guess ? ` (did you mean ${longFormOf(guess, table)}?)` : ''}`;
  }
  if (e?.code === 'ERR_PARSE_ARGS_INVALID_OPTION_VALUE') {
    const flag = (/'(-[^' ]+)/.exec(msg) || [, ''])[1];
    const long = flag.startsWith('--') ? flag : longFormOf(flag, table);
    const name = long.replace(/^--/, '');
    if (table[name]?.type === 'boolean') return `${long} takes no value`;
    if (/ambiguous/.test(msg)) {
      const at = argv.indexOf(flag);
      const next = at >= 0 && at + 1 < argv.length ? argv[at + 1] : '-...';
      return `${long} needs a value; to give one that starts with '-', write ${long}=${next}`;
    }
    return `${long} needs a value${table[name]?.value ? ` (${long} ${table[name].value} or ${long}=${table[name].value})` : ''}`;
  }
  return msg.split('\n')[0];
}

function longFormOf(flag, table) {
  if (flag.startsWith('--')) return flag;
  const short = flag.replace(/^-/, '');
  const entry = Object.entries(table).find(([, o]) => o.short === short);
  return entry ? `--${entry[0]} (-${short})` : flag;
}

/** Help text for one command, built from its table: usage lines, then one line per option. */
export function commandHelp(command) {
  const table = { ...command.options, ...HELP_OPTION };
  const lines = ['usage:', ...command.usage.map((u) => `  chairfit ${u}`), '', command.description ?? command.summary, '', 'options:'];
  const left = Object.entries(table).map(([name, o]) => `${o.short ? `-${o.short}, ` : '    '}--${name}${o.type === 'string' ? ` ${o.value ?? 'VALUE'}` : ''}`);
  const w = Math.max(...left.map((l) => l.length)) + 2;
  Object.values(table).forEach((o, i) => lines.push(`  ${left[i].padEnd(w)}${o.help ?? ''}`));
  if (command.notes) lines.push('', ...command.notes);
  return lines.join('\n') + '\n';
}
