import {
    DataFrame,
    DataObject,
    DataSerializer,
    EventEmitter,
    GeographicalPosition,
    Model,
    Node,
    NodeError,
    ReferenceSpace,
    SinkNode,
    TimeService,
    TimeUnit,
    TrajectoryService,
} from '@openhps/core';
import { NodeStatistics } from './NodeStatistics';
import { TrackStore } from './TrackStore';
import { FrameMessage, SAMPLE_SIZE, FlatSamples, ReplayAnswer } from './protocol';
import { boundedJSON } from './boundedJSON';
import { positionSample, roundSamples, toSamples, cut, thin } from './samples';

/** Options of a {@link ModelMonitor}. */
export interface ModelMonitorOptions {
    /**
     * Names or uids of the nodes whose outgoing positions are drawn as tracks (the "sources" of
     * the floor plan). Default: the inputs of every node with more than one input (the
     * contributors of a fusion, such as a merge) and every sink (the model's result); when the
     * model has no such node, its source nodes and sinks.
     */
    sources?: string[];
    /** Which objects are tracked (reference spaces never are). Default: every object with a position. */
    objectFilter?: (object: DataObject) => boolean;
    /** Samples kept per track for trails and replay. Default 4096. */
    historySize?: number;
    /** Tracks kept at most (a track is one object through one source). Default 64. */
    maxTracks?: number;
    /** Length of the window for frame rates, in model time (the TimeService's unit). Default 1000 (1 s in ms). */
    rateWindow?: number;
    /** Largest serialised frame sent to a page, in characters; larger values inside are cut. Default 65536. */
    maxFrameBytes?: number;
}

interface Watched {
    node: Node<any, any>;
    stats: NodeStatistics;
    /** Edge index of each output node. */
    edgeTo: Map<Node<any, any>, number>;
    /** Whether this node's positions are tracked, and whether it is a sink (output). */
    tap: boolean;
    sink: boolean;
    lastOut?: unknown;
    last?: DataFrame | DataFrame[];
    lastT: number;
    through: number;
    /** Serialised last frame, cached by `through`. */
    serialised?: FrameMessage;
    /** Track id of each tracked object through this node. */
    trackIds: Map<string, number>;
    off: (() => void)[];
}

/** A reused sample buffer for the hot path. */
const SCRATCH = new Float64Array(SAMPLE_SIZE);

const count = (frame: DataFrame | DataFrame[]) => (Array.isArray(frame) ? frame.length : 1);

/**
 * Watches a running model through its public events and services only: per node, the events
 * `push`, `output`, `handled` and `drop` feed a {@link NodeStatistics}; the positions of the
 * frames that leave the source nodes (see {@link ModelMonitorOptions.sources}) go into a
 * {@link TrackStore}; the last frame through each node is kept by reference and serialised only
 * when asked for. Every listener does constant work and allocates nothing that outlives the
 * frame beyond the fixed-size rings, so a watched model runs as fast as an unwatched one within
 * a few percent. Emits `track` (a new track) and `ended` (the model is being destroyed).
 */
export class ModelMonitor extends EventEmitter {
    /** The watched model. */
    public readonly model: Model<any, any>;
    /** The positions, per track. */
    public readonly tracks: TrackStore;
    /** The watched nodes, in graph order. */
    public readonly nodes: Node<any, any>[];
    /** The edges, as indices into {@link nodes}. */
    public readonly edges: [number, number][] = [];
    /** Frames through each edge. */
    public readonly edgeCounts: number[] = [];
    /** Model time when the monitor was attached. */
    public readonly start: number;
    /** Model time when the model was destroyed (undefined while it runs). */
    public end?: number;
    /** Positions of the TrajectoryService, taken when the model was destroyed (by object uid). */
    private _trajectories?: Map<string, FlatSamples>;
    private readonly _watched: Watched[] = [];
    private readonly _options: ModelMonitorOptions;
    private readonly _filter: (object: DataObject) => boolean;
    private readonly _perSecond: number;
    private readonly _time: TimeService;
    private _detached = false;
    private readonly _onDestroy = () => this.onDestroy();

    /**
     * @param model the model to watch (built)
     * @param options which sources, how much history
     */
    constructor(model: Model<any, any>, options: ModelMonitorOptions = {}) {
        super();
        this.model = model;
        this._options = options;
        this.tracks = new TrackStore(options.historySize ?? 4096, options.maxTracks ?? 64);
        const filter = options.objectFilter;
        this._filter = filter ? (o) => !(o instanceof ReferenceSpace) && filter(o) : (o) => !(o instanceof ReferenceSpace);
        const time = model.timeService;
        this._time = time;
        this._perSecond = time.toUnit(1, TimeUnit.SECOND);
        this.start = time.now();
        this.nodes = model.nodes;
        const index = new Map(this.nodes.map((n, i) => [n, i]));
        const taps = this.chooseSources();
        for (let i = 0; i < this.nodes.length; i++) {
            const node = this.nodes[i];
            const edgeTo = new Map<Node<any, any>, number>();
            for (const to of node.outputNodes) {
                const j = index.get(to);
                if (j === undefined) continue;
                edgeTo.set(to, this.edges.length);
                this.edges.push([i, j]);
                this.edgeCounts.push(0);
            }
            this._watched.push(this.watch(node, edgeTo, taps.has(node)));
        }
        // a model destroyed before it is watched has ended: it sends no 'destroy' any more
        if (model.isDestroyed) this.end = this.start;
        else model.on('destroy', this._onDestroy);
    }

    /** Whether the model is still running. */
    public get running(): boolean {
        return this.end === undefined;
    }

    /** The statistics of each node, in {@link nodes} order. */
    public get statistics(): NodeStatistics[] {
        return this._watched.map((w) => w.stats);
    }

    /** Model time now (the end time once the model is destroyed). */
    public now(): number {
        return this.end ?? this._time.now();
    }

    /** Take a sample of every node's counters (call at the update rate) and update the rates. */
    public sample(): void {
        if (!this.running) return;
        const now = this.now();
        const window = this._options.rateWindow ?? this._perSecond;
        for (const w of this._watched) w.stats.sample(now, window, this._perSecond);
    }

    /** Queue length of a node now. */
    public queue(i: number): number {
        return this._watched[i].node.queuedPushes;
    }

    /** Frames through a node so far (changes when a new frame went through). */
    public throughCount(i: number): number {
        return this._watched[i].through;
    }

    /**
     * The last frame through a node, serialised (cut to `maxFrameBytes`); cached until the next frame.
     * @returns undefined when no frame went through yet
     */
    public lastFrame(i: number): FrameMessage | undefined {
        const w = this._watched[i];
        if (!w || w.last === undefined) return w?.serialised;
        if (w.serialised && w.serialised.count === w.through) return w.serialised;
        const message: FrameMessage = { node: w.node.uid, count: w.through, t: w.lastT };
        try {
            const json = boundedJSON(DataSerializer.serialize(w.last), this._options.maxFrameBytes ?? 65536);
            message.json = json;
        } catch (e) {
            message.error = `the frame could not be serialised: ${(e as Error).message}`;
        }
        w.serialised = message;
        return message;
    }

    /**
     * The positions of the tracks between two model times, thinned to `points` per track: the
     * sinks' tracks from the model's TrajectoryService when it has one (its stored positions),
     * every other track from the kept history.
     */
    public async replay(from: number, to: number, points: number): Promise<ReplayAnswer> {
        const [first, last] = this.tracks.span();
        const start = Math.max(from, Math.min(first, this.start));
        const end = Math.min(to, Math.max(last, this.now()));
        const service = this.running ? this.model.findService(TrajectoryService) : undefined;
        const fromService = service !== undefined || this._trajectories !== undefined;
        const tracks: ReplayAnswer['tracks'] = [];
        for (const track of this.tracks.tracks) {
            let samples: FlatSamples | undefined;
            if (track.output && fromService) {
                const all = this._trajectories
                    ? this._trajectories.get(track.object)
                    : toSamples(await service!.findTrajectory(track.object, start, end));
                if (all && all.length > 0) samples = thin(cut(all, start, end), points);
            }
            tracks.push({ id: track.id, samples: roundSamples((samples ?? this.tracks.range(track.id, start, end, points)).slice()) });
        }
        return { ok: true, start, end, fromTrajectoryService: fromService, tracks };
    }

    /** Remove every listener from the model (idempotent). */
    public detach(): void {
        if (this._detached) return;
        this._detached = true;
        this.model.off('destroy', this._onDestroy);
        for (const w of this._watched) for (const off of w.off) off();
    }

    private async onDestroy(): Promise<void> {
        this.end = this._time.now();
        // the services are still there: keep what the replay and the frame panel need
        const service = this.model.findService(TrajectoryService);
        if (service) {
            this._trajectories = new Map();
            const cap = this.tracks.capacity * 4;
            for (const track of this.tracks.tracks) {
                if (!track.output || this._trajectories.has(track.object)) continue;
                try {
                    this._trajectories.set(track.object, thin(toSamples(await service.findTrajectory(track.object)), cap));
                } catch {
                    // a storage driver that fails at the end leaves the kept history for the replay
                }
            }
        }
        for (let i = 0; i < this._watched.length; i++) this.lastFrame(i);
        for (const w of this._watched) w.last = undefined;
        this.detach();
        this.emit('ended', this.end);
    }

    /** The nodes whose outgoing positions are tracked. */
    private chooseSources(): Set<Node<any, any>> {
        const named = this._options.sources;
        if (named) {
            const out = new Set<Node<any, any>>();
            for (const ref of named) {
                const node = this.nodes.find((n) => n.uid === ref || n.name === ref);
                if (!node) throw new RangeError(`@openhps/live: the model has no node named "${ref}" to track as a source`);
                out.add(node);
            }
            return out;
        }
        const sinks = this.nodes.filter((n) => n instanceof SinkNode);
        const fusionInputs = this.nodes.filter((n) => n.inputNodes.length > 1).flatMap((n) => n.inputNodes);
        if (fusionInputs.length > 0) return new Set([...fusionInputs, ...sinks]);
        return new Set([...this.nodes.filter((n) => n.outputNodes.length > 0 && n.inputNodes.length === 0), ...sinks]);
    }

    private watch(node: Node<any, any>, edgeTo: Map<Node<any, any>, number>, tap: boolean): Watched {
        const stats = new NodeStatistics();
        const sink = node instanceof SinkNode;
        const w: Watched = { node, stats, edgeTo, tap, sink, lastT: 0, through: 0, off: [], trackIds: new Map() };
        const terminal = node.outputNodes.length === 0;
        const on = (event: string, listener: (...args: any[]) => void) => {
            node.on(event, listener);
            w.off.push(() => node.off(event, listener));
        };
        on('push', (frame: DataFrame | DataFrame[]) => {
            stats.in += count(frame);
            if (terminal) this.through(w, frame);
        });
        on('output', (frame: DataFrame | DataFrame[], to: Node<any, any>) => {
            const e = edgeTo.get(to);
            if (e !== undefined) this.edgeCounts[e] += count(frame);
            if (frame === w.lastOut) return;
            w.lastOut = frame;
            stats.out += count(frame);
            this.through(w, frame);
        });
        on('handled', (_frame: unknown, ms: number, error?: unknown) => {
            stats.lastMs = ms;
            if (error !== undefined && (!(error instanceof NodeError) || error.nodeUID === node.uid)) stats.errors++;
        });
        on('drop', (frame: DataFrame | DataFrame[]) => {
            stats.drops += count(frame);
        });
        return w;
    }

    /** A frame went through a watched node: keep it, and record its positions if the node is tracked. */
    private through(w: Watched, frame: DataFrame | DataFrame[]): void {
        w.through++;
        w.last = frame;
        const now = this._time.now();
        w.lastT = now;
        if (!w.tap) return;
        if (Array.isArray(frame)) for (const f of frame) this.record(w, f, now);
        else this.record(w, frame, now);
    }

    private record(w: Watched, frame: DataFrame, now: number): void {
        const objects = frame.getObjects();
        for (let i = 0; i < objects.length; i++) {
            const object = objects[i];
            const p = object.position;
            if (p === undefined || p instanceof GeographicalPosition || !this._filter(object)) continue;
            let id = w.trackIds.get(object.uid);
            if (id === undefined) {
                const node = w.node;
                id = this.tracks.id(node.uid, node.hasName ? node.name : node.constructor.name, object.uid, object.displayName, w.sink);
                if (id >= 0) {
                    w.trackIds.set(object.uid, id); // at most maxTracks entries over all nodes
                    this.emit('track', this.tracks.tracks[id]);
                }
            }
            if (id < 0) {
                this.tracks.refused++;
                continue;
            }
            this.tracks.append(id, positionSample(p, now, SCRATCH, 0));
        }
    }
}
