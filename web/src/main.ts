// chairfit web app: the entry file only wires. Each controller owns its panel and its requests (the three.js
// editor's way): "Your body" (BodyController), "The chair" (ChairController, with the 3D view), "Try it"
// (FitController), the long jobs beside it (JobsController: the saved bodies compared on the chair, the
// catalogue ranked), and designer mode (DesignerController). They share the page's one core worker
// (CoreClient.shared()), the catalogue, the one-long-job lock and window.__app, the state the e2e tests read.
import './styles.css';
import './registerServiceWorker';  // offline use (dist/sw.js)
import { initialAppState } from './AppState';
import { Catalogue } from './Catalogue';
import { CoreClient } from './CoreClient';
import { JobLock } from './JobLock';
import { WorkerPool } from './WorkerPool';
import { BodyController } from './controllers/BodyController';
import { ChairController } from './controllers/ChairController';
import { DesignerController } from './controllers/DesignerController';
import { FitController } from './controllers/FitController';
import { JobsController } from './controllers/JobsController';
import { ShareController } from './controllers/ShareController';

function byId(id: string): HTMLElement {
  const e = document.getElementById(id);
  if (!e) throw new Error(`chairfit page: element #${id} missing`);
  return e;
}

const app = initialAppState();
window.__app = app;
const client = CoreClient.shared();
const catalogue = new Catalogue();
const jobs = new JobLock();

let firstChairShown: () => void = () => {};
const firstChair = new Promise<void>((resolve) => { firstChairShown = resolve; });
const body = new BodyController(byId('body'), client, app, firstChair);
const chair = new ChairController({
  panel: byId('panel'), viewer: byId('viewer'), legend: byId('legend'), resetView: byId('reset-view'), catalogue: byId('catalogue'), drop: byId('drop'),
}, client, app, catalogue, (target) => body.ownsDrop(target));
const fit = new FitController({ bar: byId('fit-bar'), card: byId('fit'), pressureToggle: byId('pressure-toggle') as HTMLButtonElement },
  client, app, chair, body, jobs);
const pool = new WorkerPool(client, () => CoreClient.create());
const tools = new JobsController({ family: byId('family'), ranking: byId('ranking') }, pool, app, chair, body, fit, jobs, catalogue);
const designer = new DesignerController({ panel: byId('designer'), tabs: byId('picker-tabs'), picker: document.querySelector('.chair-picker') },
  client, pool, app, chair, body, fit, jobs, catalogue);

/** Every button that starts something says what it would do, or why it cannot now. */
function updateTargets(): void {
  fit.updateTarget();
  tools.updateTargets();
  designer.updateSuggestTarget();
}
for (const s of [chair.activity, body.activity, fit.activity, jobs.changed]) s.add(updateTargets);
for (const s of [chair.changed, body.changed]) s.add(() => { updateTargets(); void fit.chairOrBodyChanged(); });
const share = new ShareController({ actions: byId('keep'), report: byId('print-report'), notice: byId('link-notice') }, app, chair, body, fit, designer, catalogue);
designer.shown.add(() => tools.markRanked(null));

async function start(): Promise<void> {
  body.start();  // the saved body: built once the worker has the body data
  // A link's catalogue chair is shown first (not the office chair and then that one).
  await chair.start(ShareController.catalogueOfLink(location.hash)).finally(firstChairShown);
  app.ready = true;
  await share.openLink(location.hash);  // a shared fit: its body, its chair, the fit made again
}

void start();
