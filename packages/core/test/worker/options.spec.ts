import { expect } from 'chai';
import * as os from 'os';
import * as path from 'path';
import {
    DataFrame,
    DataObject,
    GraphShapeBuilder,
    InvalidValueError,
    ModelBuilder,
    Service,
    WorkerNode,
    WorkerNodeOptions,
    WorkerNotSupportedError,
} from '../../src';
import { workerModel } from './helpers';
import { ScaleNode } from './fixtures/ScaleNode';

// The options a WorkerNode checks on the main thread, before any worker thread starts: the pool
// size when it is created, the queueing and fault options when its model is built (the build
// fails before the pool starts a worker), and what its getters say before it is built.

/** The error a model with this WorkerNode fails to build with (its cause, when the build wraps it). */
async function buildError(options: WorkerNodeOptions): Promise<Error | undefined> {
    const worker = new WorkerNode(() => undefined, { poolSize: 1, ...options });
    const error = await ModelBuilder.create()
        .from()
        .via(worker)
        .to()
        .build()
        .then(
            (model) => model.destroy().then(() => undefined),
            (e) => e,
        );
    return error?.cause ?? error;
}

describe('WorkerNode options checked on the main thread', () => {
    it('poolSize must be an integer >= 1; without one it is the number of CPUs minus one, at least 1', () => {
        for (const poolSize of [0, -1, 1.5, NaN])
            expect(() => new WorkerNode(() => undefined, { poolSize })).to.throw(
                InvalidValueError,
                `WorkerNode poolSize must be an integer >= 1 (got ${poolSize})`,
            );
        expect(new WorkerNode(() => undefined, { poolSize: 1 }).poolSize).to.equal(1);
        expect(new WorkerNode(() => undefined, { poolSize: 3 }).poolSize).to.equal(3);
        const cpus = typeof os.availableParallelism === 'function' ? os.availableParallelism() : os.cpus().length;
        expect(new WorkerNode(() => undefined).poolSize).to.equal(Math.max(1, cpus - 1));
    });

    it('where isSupported() says no, the constructor throws a WorkerNotSupportedError before anything else', () => {
        class NoThreads extends WorkerNode {
            public static isSupported(): boolean {
                return false;
            }
        }
        expect(() => new NoThreads(() => undefined)).to.throw(
            WorkerNotSupportedError,
            'WorkerNode is not supported in this environment: it needs Node.js worker_threads (Web Workers are not supported yet)',
        );
        expect(() => new NoThreads(undefined)).to.throw(WorkerNotSupportedError); // before the check of the worker
        expect(WorkerNode.isSupported()).to.equal(true);
    });

    it('before it is built a WorkerNode has no workers, no restarts, answers no pulls and can be destroyed', async () => {
        const worker = new WorkerNode(() => undefined, { poolSize: 2 });
        expect(worker.workers).to.deep.equal([]);
        expect(worker.restarts).to.equal(0);
        expect(worker.answersPull).to.equal(false);
        expect(worker.kind).to.equal('function');
        await worker.destroy(); // no pool to stop
        expect(() => new WorkerNode(undefined)).to.throw(
            InvalidValueError,
            'WorkerNode needs a builder function, the path of a graph file or a node instance',
        );
        expect(() => new WorkerNode(42 as any, { worker: 'fixtures/graph.js' })).to.throw(InvalidValueError, /needs a builder function/);
    });

    it('methods must be an array of named functions; invokeMethod rejects an unknown name and a node that is not built', async () => {
        expect(() => new WorkerNode(() => undefined, { methods: {} as any })).to.throw(
            InvalidValueError,
            'WorkerNode methods must be an array of { name, handler }',
        );
        expect(() => new WorkerNode(() => undefined, { methods: [null as any] })).to.throw(
            InvalidValueError,
            'WorkerNode methods need a name and a handler function each (got undefined)',
        );
        const worker = new WorkerNode(() => undefined, { name: 'pool', methods: [{ name: 'has', handler: () => true }] });
        const settle = (p: Promise<unknown>): Promise<unknown> =>
            p.then(
                () => undefined,
                (e) => e,
            );
        const unknown = (await settle(worker.invokeMethod('other'))) as Error;
        expect(unknown).to.be.instanceOf(InvalidValueError);
        expect(unknown.message).to.equal('WorkerNode "pool" has no method "other" (options.methods)');
        const notBuilt = (await settle(worker.invokeMethod('has'))) as Error;
        expect(notBuilt).to.be.instanceOf(InvalidValueError);
        expect(notBuilt.message).to.equal('WorkerNode "pool" is not built: its workers are not running');
    });

    it('a graph file, an options.worker and imports must be paths of files that exist', () => {
        expect(() => new WorkerNode('fixtures/nothing-here.ts')).to.throw(
            InvalidValueError,
            `WorkerNode: cannot find the graph file "fixtures/nothing-here.ts" (looked in ${__dirname} and ${process.cwd()})`,
        );
        // options.worker is a path only: a function given there is not a builder
        expect(() => new WorkerNode(undefined, { worker: (() => undefined) as any })).to.throw(
            InvalidValueError,
            'WorkerNode needs a builder function, the path of a graph file or a node instance',
        );
        expect(() => new WorkerNode(new ScaleNode(), { imports: [42 as any] })).to.throw(
            InvalidValueError,
            `WorkerNode: cannot find the module "42" of imports (looked in ${__dirname} and ${process.cwd()})`,
        );
    });

    it('workerBatchTime must be >= 0', async () => {
        for (const workerBatchTime of [-1, -0.5, NaN]) {
            const error = await buildError({ workerBatchTime });
            expect(error).to.be.instanceOf(InvalidValueError);
            expect(error!.message).to.equal(`WorkerNode workerBatchTime must be >= 0 (got ${workerBatchTime})`);
        }
    });

    it('workerConcurrency must be an integer >= 1, workerQueueSize, maxRetries and maxRestarts integers >= 0, workerOverflow a policy', async () => {
        const cases: Array<[WorkerNodeOptions, string]> = [
            [{ workerConcurrency: 0 }, 'WorkerNode workerConcurrency must be an integer >= 1 (got 0)'],
            [{ workerConcurrency: 2.5 }, 'WorkerNode workerConcurrency must be an integer >= 1 (got 2.5)'],
            [{ workerQueueSize: -1 }, 'WorkerNode workerQueueSize must be an integer >= 0 (got -1)'],
            [{ workerQueueSize: 0.5 }, 'WorkerNode workerQueueSize must be an integer >= 0 (got 0.5)'],
            [{ maxRetries: -1 }, 'WorkerNode maxRetries must be an integer >= 0 (got -1)'],
            [{ maxRetries: NaN }, 'WorkerNode maxRetries must be an integer >= 0 (got NaN)'],
            [{ maxRestarts: -2 }, 'WorkerNode maxRestarts must be an integer >= 0 (got -2)'],
            [{ maxRestarts: 1.5 }, 'WorkerNode maxRestarts must be an integer >= 0 (got 1.5)'],
            [
                { workerOverflow: 'drop' as any },
                'WorkerNode workerOverflow must be one of queue, drop-oldest, drop-newest, reject (got "drop")',
            ],
        ];
        for (const [options, message] of cases) {
            const error = await buildError(options);
            expect(error, message).to.be.instanceOf(InvalidValueError);
            expect(error!.message).to.equal(message);
        }
    });
});

describe('WorkerNode options that reach the workers (one worker thread each)', () => {
    class Calculator extends Service {}
    // the builder's __filename: the file that created the WorkerNode, or "[worker builder]" in options.directory
    const graph = (builder: GraphShapeBuilder): void => {
        const { CallbackNode } = require('@openhps/core');
        const file = __filename;
        builder.via(
            new CallbackNode((frame: any) => {
                frame.source.displayName = file;
            }),
        );
    };
    const methods = [
        { name: 'has', handler: (model: any, name: string): boolean => model.findService(name) !== undefined },
        // the worker's own view of its thread: its old-generation limit and command-line options
        {
            name: 'thread',
            handler: (): unknown => ({ limit: require('worker_threads').resourceLimits.maxOldGenerationSizeMb, argv: process.execArgv }),
        },
    ];

    it("the smallest allowed values (0, and 1 for workerConcurrency) are accepted; by default a worker finds the main thread's services", async () => {
        const worker = new WorkerNode(graph, {
            poolSize: 1,
            workerConcurrency: 1,
            workerQueueSize: 0,
            workerBatchTime: 0,
            maxRetries: 0,
            maxRestarts: 0,
            execArgv: ['--no-deprecation'],
            resourceLimits: { maxOldGenerationSizeMb: 512 },
            methods,
        });
        const { model, done } = await workerModel(worker, { count: 1, services: [new Calculator()] });
        expect(worker.workers.map((w) => w.state)).to.deep.equal(['ready']);
        await model.push(new DataFrame(new DataObject('a')));
        expect((await done).map((f) => [f.source!.uid, f.source!.displayName])).to.deep.equal([['a', __filename]]);
        expect(await worker.invokeMethod('has', 'Calculator')).to.equal(true);
        // execArgv and resourceLimits reach the worker thread
        const thread = await worker.invokeMethod('thread');
        expect(thread.limit).to.equal(512);
        expect(thread.argv).to.include('--no-deprecation');
        expect(thread.argv).to.include('--conditions=openhps-src');
        await model.destroy();
    });

    it('an option of the main thread that workers refuse is left out of theirs, and the worker starts', async () => {
        // a per-process flag (worker threads refuse --title); a new one per run, since refused
        // flags are remembered for the process
        const flag = `--title=openhps-options-spec-${process.hrtime.bigint()}`;
        const saved = process.execArgv;
        process.execArgv = [...saved, flag];
        let built: Awaited<ReturnType<typeof workerModel>>;
        const worker = new WorkerNode(graph, { poolSize: 1, methods });
        try {
            built = await workerModel(worker, { count: 1 });
        } finally {
            process.execArgv = saved;
        }
        expect(worker.workers.map((w) => w.state)).to.deep.equal(['ready']);
        const thread = await worker.invokeMethod('thread');
        expect(thread.argv).to.not.include(flag);
        expect(thread.argv).to.include('--conditions=openhps-src');
        await built.model.push(new DataFrame(new DataObject('c')));
        expect((await built.done).map((f) => f.source!.uid)).to.deep.equal(['c']);
        await built.model.destroy();
    });

    it("proxyServices false: a worker finds none of the main thread's services (and options.directory is its builder's folder)", async () => {
        const directory = path.join(__dirname, 'fixtures');
        const worker = new WorkerNode(graph, { poolSize: 1, proxyServices: false, methods, directory });
        const { model, done } = await workerModel(worker, { count: 1, services: [new Calculator()] });
        expect(await worker.invokeMethod('has', 'Calculator')).to.equal(false);
        await model.push(new DataFrame(new DataObject('b')));
        expect((await done).map((f) => f.source!.displayName)).to.deep.equal([path.join(directory, '[worker builder]')]);
        await model.destroy();
    });
});
