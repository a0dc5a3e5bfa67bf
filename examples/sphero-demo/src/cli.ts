import * as fs from 'fs';
import { runDemo, DemoOptions } from './demo';
import { formatTable, MAPPINGS } from './report';
import { Progress } from './progress';

const USAGE = `Usage: openhps-sphero-demo [options]

Runs the paper's Sphero demonstrator: four positioning sources (video, the Sphero's internal
position, the input control and dead reckoning) fused into one position, then evaluated as in
the paper's Table 3 and against the simulator's ground truth.

Options:
  --seed N             seed of the simulation (default 42)
  --duration S         simulate only the first S seconds of the trajectory (default: all, ~96 s)
  --out DIR            output folder for position.csv, report.md and plots (default out)
  --realtime           run on the wall clock instead of virtual time
  --sphero sim|ble|serial:PATH
                       the toy: simulated (default), over Bluetooth, or a serial port
  --camera sim|none|FILE|DEVICE
                       the camera: simulated (default), none, a video file or a V4L2 device
  --backend native|wasm
                       force an OpenCV backend
  --floor-plane        map the blob onto the floor (the paper's video space) instead of onto the plane
                       of the ball's centre (the calibrated camera, the default of the simulated camera)
  --full-resolution    simulate the listing's video resolution (1040x800 warp) instead of 520x400
  --no-plots           skip the plots
  --no-variants        only the live run with all sources, no evaluation variants
  --no-estimator       skip the state estimator's table (the second table)
  --live               watch the model in the browser: serves a live view on 127.0.0.1 (floor plan,
                       positions per source, the graph with its counters, a replay slider); with
                       --realtime at real speed, on virtual time the page replays when the run ends.
                       Keeps serving after the run until Ctrl-C.
  --port N             port of the live view (default 8080; 0 picks a free one)
  -h, --help           show this help
`;

/** A mistake in how the demo was called: printed as one line, without a stack trace. */
export class UsageError extends Error {}

/** What the command line asks for. */
export type CliOptions = DemoOptions & { help?: boolean; backend?: string; fullResolution?: boolean; floorPlane?: boolean; live?: boolean; port?: number };

/** Parse the command line. */
export function parseArgs(argv: string[]): CliOptions {
    const o: CliOptions = {};
    const value = (i: number, flag: string) => {
        const v = argv[i + 1];
        if (v === undefined || v.startsWith('--')) throw new UsageError(`${flag} needs a value (see --help)`);
        return v;
    };
    for (let i = 0; i < argv.length; i++) {
        const a = argv[i];
        switch (a) {
            case '-h':
            case '--help': o.help = true; break;
            case '--seed': {
                const n = Number(value(i++, a));
                if (!Number.isInteger(n)) throw new UsageError(`--seed needs a whole number, not "${argv[i]}"`);
                o.seed = n;
                break;
            }
            case '--duration': {
                const s = Number(value(i++, a));
                if (!(s > 0)) throw new UsageError(`--duration needs a positive number of seconds, not "${argv[i]}"`);
                o.duration = s * 1000;
                break;
            }
            case '--out': o.out = value(i++, a); break;
            case '--realtime': o.realtime = true; break;
            case '--sphero': {
                const v = value(i++, a);
                if (!(v === 'sim' || v === 'ble' || /^serial:.+/.test(v))) throw new UsageError(`--sphero takes sim, ble or serial:PATH, not "${v}"`);
                o.sphero = v;
                break;
            }
            case '--camera': o.camera = value(i++, a); break;
            case '--backend': {
                const v = value(i++, a);
                if (v !== 'native' && v !== 'wasm') throw new UsageError(`--backend takes native or wasm, not "${v}"`);
                o.backend = v;
                break;
            }
            case '--no-plots': o.plots = false; break;
            case '--full-resolution': o.fullResolution = true; break;
            case '--floor-plane': o.floorPlane = true; break;
            case '--no-variants': o.variants = false; break;
            case '--no-estimator': o.estimator = false; break;
            case '--live': o.live = true; break;
            case '--port': {
                const n = Number(value(i++, a));
                if (!Number.isInteger(n) || n < 0 || n > 65535) throw new UsageError(`--port needs a port number from 0 to 65535, not "${argv[i]}"`);
                o.port = n;
                break;
            }
            default: throw new UsageError(`unknown option "${a}" (see --help)`);
        }
    }
    if (o.port !== undefined && !o.live) throw new UsageError('--port is the port of the live view: use it with --live');
    return o;
}

/** A one-line message for the errors a user can fix. */
function explain(e: any): string | undefined {
    if (e instanceof UsageError) return e.message;
    const name = e?.name ?? '';
    if (name === 'TransportUnavailableError') {
        return `no Sphero over Bluetooth: ${e.message}. Use --sphero sim, or --sphero serial:PATH for a serial connection.`;
    }
    if (e?.code === 'ENOENT' || /No such file|cannot open|not found/i.test(String(e?.message))) {
        return `${e.message}. Check the path, or use --camera sim / --sphero sim.`;
    }
    if (name === 'VideoSourceError' || name === 'BackendUnavailableError') return `${e.message}. Use --camera sim or --camera none.`;
    if (name === 'LivePortInUseError') return `the live view cannot start: ${e.message.replace('choose another port', 'choose another --port')}`;
    return undefined;
}

async function main(argv: string[]): Promise<number> {
    let options: CliOptions;
    try {
        options = parseArgs(argv);
    } catch (e) {
        console.error(`openhps-sphero-demo: ${(e as Error).message}`);
        return 2;
    }
    if (options.help) {
        process.stdout.write(USAGE);
        return 0;
    }
    if (options.backend) process.env.OPENHPS_OPENCV_BACKEND = options.backend;
    const camera = options.camera ?? 'sim';
    if (camera !== 'sim' && camera !== 'none' && !fs.existsSync(camera)) {
        console.error(`openhps-sphero-demo: camera "${camera}" does not exist. Use --camera sim (simulated) or --camera none.`);
        return 2;
    }
    const progress = new Progress();
    let live: import('./live').DemoLiveView | undefined;
    try {
        if (options.live) {
            const { DemoLiveView } = await import('./live');
            live = await DemoLiveView.start(options.port ?? 8080);
            live.configure(options);
            console.log(`live view: ${live.url}`);
        }
        if (camera !== 'none') {
            const { videoSetup } = await import('./camera');
            options.video = await videoSetup(camera, options.seed ?? 42, options.fullResolution ? 'paper' : 'fast', options.floorPlane ? 'floor-plane' : 'calibrated');
        }
        const result = await runDemo({ ...options, onProgress: (d, t, f, p) => progress.update(d, t, f, p) });
        progress.done();
        if (result.mapping) console.log(MAPPINGS + '\n');
        console.log(formatTable(result.rows));
        console.log('');
        for (const r of result.rows) if (r.recovery) console.log(`${r.name}: recovered within ${(r.recovery.worst / 1000).toFixed(2)} s after the blind spot`);
        if (result.estimatorRows.length > 0) {
            console.log('');
            console.log('State estimator (StateEstimationNode), the same recording:');
            console.log(formatTable(result.estimatorRows));
            console.log('');
            for (const r of result.estimatorRows) if (r.recovery) console.log(`estimator, ${r.name}: recovered within ${(r.recovery.worst / 1000).toFixed(2)} s after the blind spot`);
        }
        if (result.otherMapping) {
            console.log('');
            console.log(`The same blobs through the other video mapping (${result.otherMapping.mapping}):`);
            console.log(formatTable(result.otherMapping.rows));
        }
        console.log(`wall time: ${Object.entries(result.phases).map(([k, v]) => `${k} ${(v / 1000).toFixed(1)} s`).join(', ')}`);
        console.log(`seed ${result.seed}, ${(result.duration / 1000).toFixed(1)} s simulated in ${(result.wallMs / 1000).toFixed(1)} s; wrote ${result.files.join(', ')}`);
        if (live) {
            console.log(`live run: ${result.rows[0].track.length} fused positions, ${result.detections} detections, ${result.sensorSamples} sensor samples`);
            console.log(`live view: ${live.url} (the run has ended: the page replays it; Ctrl-C to stop)`);
            await live.untilStopped();
        }
        return 0;
    } catch (e) {
        progress.done();
        await live?.stop();
        const msg = explain(e);
        if (msg) {
            console.error(`openhps-sphero-demo: ${msg}`);
            return 1;
        }
        throw e;
    }
}

if (require.main === module) {
    main(process.argv.slice(2)).then((code) => process.exit(code), (e) => {
        console.error(e);
        process.exit(1);
    });
}
