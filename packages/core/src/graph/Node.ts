import { EventEmitter, Listener } from '../utils/EventEmitter';
import { generateUUID } from '../utils/uuid';
import { DataFrame } from '../data/DataFrame';
import { Edge } from './Edge';
import { NodeOptions, OverflowPolicy, PullOptions, PushOptions } from './options';
import { overflow, overflowPolicy } from './overflow';
import { BackpressureError, InvalidFrameError, NodeError, DestroyedError, InvalidValueError } from '../utils/errors';
import { OpenHPSError } from '../utils/OpenHPSError';
import type { Model } from '../model/Model';
import { TimeService } from '../services/TimeService';
import { whenCompleted } from './completion';

const noop = () => undefined;

/** Errors already emitted upstream, so an error that rejects several nested pushes is reported once. */
const reported = new WeakSet<object>();

interface Queued {
    frame: DataFrame | DataFrame[];
    options: PushOptions;
    resolve: () => void;
    reject: (e: unknown) => void;
}

/**
 * A node of a positioning model's graph: it receives frames (`push`) and requests for frames
 * (`pull`), and passes frames on to the nodes after it. Inlets and outlets are internal: a node
 * cannot choose which edge it pushes into.
 *
 * - `push(frame)` resolves when *this* node has handled the frame, not when the whole graph
 *   has. An error thrown while handling rejects the push (whether or not anyone awaits it) and
 *   is reported once: the node that pushed the frame gets it in `onDownstreamError`, which
 *   emits it upstream as an `error` event that reaches the model (a push from outside the
 *   graph is emitted upstream from the failing node itself). Pushes that the error rejects on
 *   the way back (a placeholder, the model's inlet) do not report it again.
 * - `pull()` is forwarded upstream until a node can answer; the answer arrives as a push.
 * - Events: `build`, `ready`, `destroy`, `push`, `completed` and `error` (upstream, once per
 *   node), `drop` (a frame dropped by the overflow policy).
 * - Observation events, for monitors such as `@openhps/live` (nothing is measured or emitted
 *   while nobody listens to them): `handled` (frame, ms, error) after this node finished
 *   handling a push, with the wall-clock milliseconds it took (`performance.now()`, since
 *   processing time is a property of the machine, not of the model's clock) and the error that
 *   rejected it (undefined on success); `output` (frame, node) for every frame this node pushes
 *   into one of its outlets, with the node it goes to.
 *
 * A plain Node passes every frame through unchanged. Extend {@link ProcessingNode},
 * {@link SourceNode} or {@link SinkNode} rather than Node itself.
 */
export class Node<In extends DataFrame = DataFrame, Out extends DataFrame = In> extends EventEmitter {
    /** Unique identifier. */
    public uid: string;
    /** Options the node was created with. */
    public options: NodeOptions;
    private _model?: Model<any, any>;
    private _pushHandlers?: Listener[];
    /** @internal incoming edges */
    public inlets: Edge[] = [];
    /** @internal outgoing edges */
    public outlets: Edge[] = [];
    private _name?: string;
    private _active = 0;
    private _queue: Queued[] = [];
    private _concurrency: number;
    private _queueSize: number;
    private _overflow: OverflowPolicy;
    private _destroyed = false;

    constructor(options: NodeOptions = {}) {
        super();
        this.options = options;
        this.uid = options.uid ?? generateUUID();
        this._name = options.name;
        this._concurrency = options.concurrency ?? Infinity;
        this._queueSize = options.queueSize ?? 1000;
        this._overflow = overflowPolicy(options.overflow, 'drop-oldest', `Node overflow`);
    }

    /**
     * The model this node belongs to (set when the model is built). When it is set, a Node
     * subclass that keeps the pass-through `handlePush` takes the `push` listeners it already has
     * as its push handlers (upstream 1.x's form, see {@link handlePush}).
     */
    public get model(): Model<any, any> | undefined {
        return this._model;
    }

    public set model(model: Model<any, any> | undefined) {
        this._model = model;
        if (
            model &&
            (model as unknown) !== this &&
            !this._pushHandlers &&
            this.constructor !== Node &&
            this.handlePush === Node.prototype.handlePush
        ) {
            this._pushHandlers = this.listeners('push');
            this.removeAllListeners('push');
        }
    }

    /** The model this node belongs to: upstream 1.x's name for {@link model}. */
    public get graph(): Model<any, any> | undefined {
        return this._model;
    }

    /** The node's name (default its uid). Names connect shapes: `from("name")`. */
    public get name(): string {
        return this._name ?? this.uid;
    }

    public set name(name: string) {
        this._name = name;
    }

    /** Whether a name was given explicitly. */
    public get hasName(): boolean {
        return this._name !== undefined;
    }

    /** Whether this node may drop, delay or hold frames (so it can break a feedback cycle). */
    public get breaksCycles(): boolean {
        return this.options.breaksCycles ?? false;
    }

    /** Number of pushes being handled right now. */
    public get activePushes(): number {
        return this._active;
    }

    /** Whether a push now would be handled at once (fewer than `concurrency` pushes are running). */
    public isAvailable(): boolean {
        return !this._destroyed && this._active < this._concurrency;
    }

    /**
     * Change options after creation (merged into the current ones). `name` renames the node;
     * `concurrency`, `queueSize` and `overflow` apply to the next pushes. `uid` cannot change.
     *
     * @throws {InvalidValueError} For a different `uid`, or once the node belongs to a built model
     */
    public setOptions(options: Partial<NodeOptions>): this {
        if (options.uid !== undefined && options.uid !== this.uid) {
            throw new InvalidValueError(`Node "${this.name}": the uid cannot change (got "${options.uid}")`);
        }
        if (this.model?.isBuilt && options.name !== undefined && options.name !== this.name) {
            throw new InvalidValueError(`Node "${this.name}" belongs to a built model: its name cannot change`);
        }
        this.options = { ...this.options, ...options };
        if (options.name !== undefined) this._name = options.name;
        if (options.concurrency !== undefined) this._concurrency = options.concurrency;
        if (options.queueSize !== undefined) this._queueSize = options.queueSize;
        if (options.overflow !== undefined) this._overflow = overflowPolicy(options.overflow, this._overflow, `Node overflow`);
        return this;
    }

    /** The node's options. */
    public getOptions(): NodeOptions {
        return this.options;
    }

    /** Number of pushes waiting for a free slot. */
    public get queuedPushes(): number {
        return this._queue.length;
    }

    /** The nodes directly before this one. */
    public get inputNodes(): Node<any, any>[] {
        return this.inlets.map((e) => e.inputNode);
    }

    /** The nodes directly after this one. */
    public get outputNodes(): Node<any, any>[] {
        return this.outlets.map((e) => e.outputNode);
    }

    /**
     * Connect this node's output to `to` (a new edge; by the builder).
     * @internal
     */
    public _link(to: Node<any, any>): void {
        const edge = new Edge(this, to);
        this.outlets.push(edge);
        to.inlets.push(edge);
    }

    /**
     * Undo the builder's links of a failed build: this node's outlets and `to`'s inlets go.
     * @internal
     */
    public _unlink(to: Node<any, any>): void {
        this.outlets = [];
        to.inlets = [];
    }

    /**
     * Give this node a frame (or an array of frames) to handle.
     * @returns a promise that resolves when this node has handled it
     */
    public push(frame: In | In[], options: PushOptions = {}): Promise<void> {
        const p = this._push(frame, options);
        // the failure is reported as an `error` event (once, however many pushes it rejects), so a
        // push that nobody awaits neither loses it nor becomes an unhandled rejection
        p.catch((e) => this.reportFailure(e, options.lastNode));
        return p;
    }

    /**
     * Report an error that rejected a push or pull of this node: the node that pushed the frame
     * (when it is one of this node's inputs) hears of it through `onDownstreamError`, otherwise
     * the error is emitted upstream from this node. An error already reported is not reported again.
     */
    private reportFailure(error: unknown, pushedBy: string | undefined): void {
        if (reported.has(error as object) || this.model?.isDestroyed) return; // reported already, or nobody left to tell
        const pusher = pushedBy === undefined ? undefined : this.inlets.find((e) => e.inputNode.uid === pushedBy)?.inputNode;
        if (pusher) pusher.onDownstreamError(error);
        else this.emitUpstream('error', error);
    }

    private _push(frame: In | In[], options: PushOptions): Promise<void> {
        if (this._destroyed) return Promise.reject(new DestroyedError(`Node "${this.name}" was destroyed`));
        const invalid = this.validateFrame(frame);
        if (invalid) return Promise.reject(new InvalidFrameError(`Node "${this.name}" received ${invalid}`));
        // time belongs to the model: a frame without a timestamp takes the time of the model it enters
        const time = this.model?.timeService;
        if (time !== undefined) stamp(frame, time);
        if (this._active < this._concurrency) return this._run(frame, options);
        return new Promise<void>((resolve, reject) => {
            const item: Queued = { frame, options, resolve, reject };
            if (this._queue.length < this._queueSize) {
                this._queue.push(item);
                return;
            }
            const outcome = overflow(this._queue, item, this._overflow);
            if (outcome.dropped) {
                this.emit('drop', outcome.dropped.frame);
                outcome.dropped.resolve();
            } else if (!outcome.queued) reject(new BackpressureError(`Node "${this.name}" is full (${this._queue.length} queued)`));
        });
    }

    private async _run(frame: In | In[], options: PushOptions): Promise<void> {
        this._active++;
        const model = this.model;
        model?._workStarted(); // the push is work of the model until it settles (as model.track counts)
        const started = this.listenerCount('handled') !== 0 ? performance.now() : -1;
        let failure: NodeError | undefined;
        try {
            // what the synchronous part of the handler creates takes the time of this node's model
            const previous = TimeService.enter(model?.timeService);
            let handled: Promise<void> | void;
            try {
                if (this.listenerCount('push')) this.emit('push', frame, options);
                handled = this.handlePush(frame, options);
            } finally {
                TimeService.leave(previous);
            }
            await handled;
        } catch (e) {
            failure = this.wrapError(e, frame);
            throw failure;
        } finally {
            this._active--;
            model?._workEnded();
            if (started >= 0) this.emit('handled', frame, performance.now() - started, failure);
            if (this._queue.length > 0 && this._active < this._concurrency) {
                const next = this._queue.shift()!;
                this._run(next.frame as In | In[], next.options).then(next.resolve, next.reject);
            }
        }
    }

    /** Why a frame is not acceptable, or undefined when it is. */
    protected validateFrame(frame: unknown): string | undefined {
        if (frame === undefined || frame === null) return `${frame} instead of a DataFrame`;
        if (Array.isArray(frame)) {
            for (const f of frame) if (!(f instanceof DataFrame)) return `an array holding ${describe(f)} instead of DataFrames`;
            return undefined;
        }
        if (!(frame instanceof DataFrame)) return `${describe(frame)} instead of a DataFrame`;
        return undefined;
    }

    /** Wrap an error thrown while handling a frame into a NodeError naming this node and the frame. */
    protected wrapError(e: unknown, frame?: DataFrame | DataFrame[]): NodeError {
        if (e instanceof NodeError) return e;
        const frameUID = frame && !Array.isArray(frame) ? frame.uid : undefined;
        const message = e instanceof Error ? e.message : String(e);
        const on = frame === undefined ? '' : ` on frame ${frameUID ?? '(array)'}`;
        const err = new NodeError(`Node "${this.name}" failed${on}: ${message}`, this.uid, frameUID, e);
        if (e instanceof OpenHPSError || e instanceof Error) err.stack = `${err.stack}\nCaused by: ${e.stack}`;
        return err;
    }

    /**
     * Handle a pushed frame. The default passes it on to every outlet. Subclasses override this
     * (ProcessingNode calls `process`, SinkNode calls `onPush`).
     *
     * Upstream 1.x's form works too: a Node subclass that does not override this method and
     * registers `push` listeners before it joins a model (in its constructor:
     * `this.on('push', this.onPush.bind(this))`) is handled by those listeners instead. They
     * push to `this.outlets` themselves (nothing is forwarded for them) and the push resolves
     * or rejects with the promises they return. `push` listeners added after the node joined a
     * model only observe, as on every other node.
     */
    protected handlePush(frame: In | In[], options: PushOptions): Promise<void> | void {
        const handlers = this._pushHandlers;
        if (handlers && handlers.length) return Promise.all(handlers.map((h) => h.call(this, frame, options))).then(noop);
        this.forward(frame as unknown as Out, options);
    }

    /**
     * Pass a frame on to every outlet, without waiting for them. A rejected outlet push is
     * reported as an `error` event upstream (the failing node calls this node's
     * {@link onDownstreamError}).
     */
    protected forward(frame: Out | Out[], options: PushOptions = {}): void {
        const outlets = this.outlets;
        if (outlets.length === 0) return;
        const opts: PushOptions = { ...options, sourceNode: this.uid, lastNode: this.uid };
        for (let i = 0; i < outlets.length; i++) outlets[i].push(frame, opts);
    }

    /**
     * Pass a frame on to every outlet and wait until each has handled it (rejects on the first
     * error). Useful for shapes that must keep order.
     */
    protected forwardAndWait(frame: Out | Out[], options: PushOptions = {}): Promise<void> {
        const opts: PushOptions = { ...options, sourceNode: this.uid, lastNode: this.uid };
        return Promise.all(this.outlets.map((o) => o.push(frame, opts))).then(noop);
    }

    /**
     * Called (once per error) when a push from this node into one of its outlets failed, awaited
     * or not. Default: emit it upstream from this node, so it reaches the model's `error` event.
     */
    protected onDownstreamError(error: unknown): void {
        this.emitUpstream('error', error);
    }

    /**
     * Resolves when the `completed` event of a frame (by uid) reaches this node, i.e. a sink after
     * it handled the frame; rejects with a DestroyedError when the node is destroyed first.
     *
     * @example
     * ```ts
     * const done = model.findNodeByName('input')!.onceCompleted(frame.uid);
     * model.findNodeByName('input')!.push(frame);
     * await done;
     * ```
     */
    public onceCompleted(frameUID: string): Promise<void> {
        return whenCompleted(this, [frameUID], `node "${this.name}"`);
    }

    /**
     * Emit an event on this node and on every node upstream of it (each once, also in cycles),
     * then on the model. Use `emitUpstream('error', error)` to report an error that is not tied
     * to a push (a device that failed, a file that went away): it reaches the model's `error`
     * event, or its logger when nobody listens. An error is emitted once: emitting the same error
     * object again, or an error whose `cause` chain holds one already emitted, does nothing.
     */
    public emitUpstream(event: 'error' | 'completed' | string, payload: unknown, _forwarded = false): void {
        // an error is reported once, whichever pushes it rejected; `_forwarded` (@internal): a nested
        // model passes on an error it reported already, into the graph around it
        if (event === 'error' && !_forwarded && !firstReport(payload)) return;
        const seen = new Set<Node<any, any>>();
        const stack: Node<any, any>[] = [this];
        let handled = false; // a node's onUpstreamError took the error: it does not reach the model
        while (stack.length > 0) {
            const node = stack.pop()!;
            if (seen.has(node)) continue;
            seen.add(node);
            if (node.listenerCount(event) > 0) node.emit(event, payload);
            if (event === 'error' && node !== this && node.onUpstreamError(payload)) {
                handled = true;
                continue;
            }
            for (const inlet of node.inlets) stack.push(inlet.inputNode);
        }
        const model = this.model;
        if (model && !handled && !seen.has(model)) model.emitModelEvent(event, payload);
    }

    /**
     * Called when an error passes this node on its way upstream. Return true to mark it handled
     * (it then stops here and does not reach the model).
     */
    protected onUpstreamError(_error: unknown): boolean {
        return false;
    }

    /**
     * Ask for data. The default forwards the pull to every inlet; sources answer by pushing.
     * Pulls are forwarded once per node, so they terminate in cycles.
     */
    public pull(options: PullOptions = {}): Promise<void> {
        const p = this._pull(options);
        p.catch((e) => this.reportFailure(e, undefined)); // reported once, also when nobody awaits the pull
        return p;
    }

    private async _pull(options: PullOptions): Promise<void> {
        const visited: Set<string> = options._visited ?? new Set();
        if (visited.has(this.uid)) return;
        visited.add(this.uid);
        const model = this.model;
        model?._workStarted(); // the pull is work of the model until it settles (as model.track counts)
        try {
            const previous = TimeService.enter(model?.timeService);
            let handled: Promise<void>;
            try {
                handled = this.handlePull({ ...options, _visited: visited });
            } finally {
                TimeService.leave(previous);
            }
            await handled;
        } catch (e) {
            throw e instanceof OpenHPSError ? e : this.wrapError(e);
        } finally {
            model?._workEnded();
        }
    }

    /**
     * Whether a model pull should reach this node directly: true for nodes that answer a pull
     * with data of their own (sources, buffers, WorkerNodes whose graphs have sources).
     */
    public get answersPull(): boolean {
        return false;
    }

    /** Handle a pull. The default forwards it to every inlet. */
    protected handlePull(options: PullOptions): Promise<void> {
        const opts = { ...options, requestedNode: this.uid };
        return Promise.all(this.inlets.map((e) => e.inputNode.pull(opts))).then(noop);
    }

    /** Whether destroy() was called. */
    public get isDestroyed(): boolean {
        return this._destroyed;
    }

    /** Stop the node: clears its queue and emits `destroy` (async listeners are awaited). */
    public async destroy(): Promise<void> {
        if (this._destroyed) return;
        this._destroyed = true;
        for (const q of this._queue.splice(0)) q.resolve();
        await this.emitAsync('destroy');
    }
}

/**
 * Whether an error is reported for the first time (neither it nor an error in its `cause` chain
 * was emitted upstream before); it and its causes are remembered as reported. The chain is
 * followed 16 errors deep at most (so a chain that loops back ends).
 */
function firstReport(error: unknown): boolean {
    const chain: object[] = [];
    for (let e = error; e !== null && (typeof e === 'object' || typeof e === 'function') && chain.length < 16; e = (e as any).cause) {
        if (reported.has(e as object)) return false;
        chain.push(e as object);
    }
    for (const e of chain) reported.add(e);
    return true;
}

/** Stamp frames that have no timestamp yet (with their objects); sinks stamp every object. */
function stamp(frame: DataFrame | DataFrame[], time: TimeService): void {
    if (!Array.isArray(frame)) {
        if (frame._createdTimestamp === undefined) frame.stamp(time);
        return;
    }
    for (let i = 0; i < frame.length; i++) if (frame[i]._createdTimestamp === undefined) frame[i].stamp(time);
}

function describe(v: unknown): string {
    if (v === null || v === undefined) return String(v);
    if (typeof v === 'object') return `a ${(v as object).constructor?.name ?? 'object'}`;
    return `a ${typeof v}`;
}
