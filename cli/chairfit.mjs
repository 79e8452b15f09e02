#!/usr/bin/env node
// chairfit command line: the same wasm core as the browser, driven from node.
//   chairfit <command> [options]      one module per command in cli/commands/ (found by listing the folder)
//   chairfit <command> --help         the command's usage and options
//   chairfit --help | --version
// Exit codes: 0 success; 2 bad usage or bad input, with one line on stderr naming the file and the problem
// (every error that reaches here, a filesystem error, a wasm trap or out-of-memory included). Set
// CHAIRFIT_DEBUG=1 to see the stack as well.
import { readdirSync, readFileSync } from 'node:fs';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { join } from 'node:path';
import { parseCommand, commandHelp, UsageError } from './args.mjs';
import { describeError } from '../lib/errors.js';
import { withScaleFlags } from './common.mjs';
import { nearest } from '../lib/text.js';

const COMMANDS_DIR = fileURLToPath(new URL('./commands/', import.meta.url));

async function loadCommands() {
  const files = readdirSync(COMMANDS_DIR).filter((f) => f.endsWith('.mjs')).sort();
  const commands = await Promise.all(files.map(async (f) => (await import(pathToFileURL(join(COMMANDS_DIR, f)).href)).default));
  return commands.sort((a, b) => (a.order ?? 99) - (b.order ?? 99) || a.name.localeCompare(b.name));
}

function version() {
  return JSON.parse(readFileSync(new URL('../package.json', import.meta.url), 'utf8')).version;
}

function usage(commands) {
  const w = Math.max(...commands.map((c) => c.name.length)) + 2;
  return ['usage: chairfit <command> [options]      (chairfit <command> --help for its options)', '',
    'commands:', ...commands.map((c) => `  ${c.name.padEnd(w)}${c.summary}`), '',
    'options: -h, --help (this text), --version', ''].join('\n');
}

async function main(argv) {
  const commands = await loadCommands();
  const [first, ...rest] = argv;
  if (first === undefined) {
    process.stderr.write(usage(commands));
    return 2;
  }
  if (first === '--help' || first === '-h' || first === 'help') {
    const target = first === 'help' && rest[0] ? commands.find((c) => c.name === rest[0]) : null;
    process.stdout.write(target ? commandHelp(target) : usage(commands));
    return 0;
  }
  if (first === '--version') {
    process.stdout.write(`${version()}\n`);
    return 0;
  }
  if (first.startsWith('-')) throw new UsageError(`unknown option ${first} before the command (chairfit --help lists the commands)`);
  const command = commands.find((c) => c.name === first);
  if (!command) {
    throw new UsageError(`unknown command '${first}' (did you mean '${nearest(first, commands.map((c) => c.name))}'?)`);
  }
  const parsed = parseCommand(command, rest);
  if (parsed.help) {
    process.stdout.write(commandHelp(command));
    return 0;
  }
  await command.run(parsed);
  return 0;
}

main(process.argv.slice(2)).then(
  (code) => { process.exitCode = code; },
  (err) => {
    const line = err instanceof UsageError ? err.message : describeError(withScaleFlags(err)).message;
    process.stderr.write(`chairfit: ${line}\n`);
    if (process.env.CHAIRFIT_DEBUG) process.stderr.write(`${err?.stack ?? err}\n`);
    process.exitCode = 2;
  },
);
