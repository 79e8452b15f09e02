// The frame of a long job's section beside "Try it" (the saved bodies compared, the catalogue ranked): a
// heading, a line saying what the button will do, the button, its progress row with Cancel, a status
// note, and the result. Each part has the id or test id `<key>-…` the page and its tests find it by.
import { ProgressRow } from './ProgressRow';
import { el } from './dom';

export interface ToolSectionOptions {
  /** prefix of the ids: "family" gives #family-heading, #family-intro, … */
  key: string;
  heading: string;
  /** the button's id (without the key) and words */
  buttonId: string;
  buttonText: string;
  /** what the progress row says it is doing: "comparing your bodies" */
  working: string;
  onRun(): void;
  onCancel(): void;
}

export interface ToolSectionParts {
  intro: HTMLElement;
  button: HTMLButtonElement;
  progress: ProgressRow;
  note: HTMLElement;
  result: HTMLElement;
}

/** Builds the section's parts into `root` (marked as a tool, labelled by its heading). */
export function buildToolSection(root: HTMLElement, o: ToolSectionOptions): ToolSectionParts {
  root.classList.add('tool');
  const heading = el('h2', 'section-heading', o.heading);
  heading.id = `${o.key}-heading`;
  root.setAttribute('aria-labelledby', heading.id);
  const intro = el('p', 'muted small');
  intro.id = `${o.key}-intro`;
  const button = el('button', 'button', o.buttonText);
  button.type = 'button';
  button.id = `${o.key}-${o.buttonId}`;
  button.setAttribute('aria-describedby', intro.id);
  button.addEventListener('click', () => o.onRun());
  const progress = new ProgressRow(o.key, o.working, () => o.onCancel());
  const note = el('p', 'fit-note');
  note.setAttribute('role', 'status');
  note.dataset.testid = `${o.key}-note`;
  const result = el('div', 'tool-result');
  result.dataset.testid = `${o.key}-result`;
  root.append(heading, intro, button, progress.root, note, result);
  return { intro, button, progress, note, result };
}
