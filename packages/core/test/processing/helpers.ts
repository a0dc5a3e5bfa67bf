import {
    Absolute2DPosition,
    Absolute3DPosition,
    CallbackSinkNode,
    DataFrame,
    DataObject,
    EstimatorDrop,
    Model,
    ModelBuilder,
    Node,
    NodeData,
    NodeDataService,
    StateEstimationNode,
    StateEstimationOptions,
    VirtualTimeService,
} from '../../src';

/**
 * Push each frame through `node` (from() -> node -> sink), with the virtual clock set to the
 * frame's creation time first; the frames that reach the sink, and the (destroyed) model.
 */
export async function run(
    node: Node<any, any>,
    frames: DataFrame[],
    time = new VirtualTimeService(),
): Promise<{ out: DataFrame[]; model: Model }> {
    const out: DataFrame[] = [];
    const model = await ModelBuilder.create()
        .addService(time)
        .from()
        .via(node)
        .to(new CallbackSinkNode((f) => void out.push(f as DataFrame)))
        .build();
    for (const f of frames) {
        await time.setTime(Math.max(time.now(), f.createdTimestamp));
        await model.push(f);
        await model.whenIdle();
    }
    await model.destroy();
    return { out, model };
}

/** A frame created at `t` (ms) whose source object `uid` has `position` (its timestamp left as it is). */
export function frameAt(t: number, position?: Absolute2DPosition | Absolute3DPosition, uid = 'obj'): DataFrame {
    const o = new DataObject(uid);
    if (position) o.setPosition(position);
    const f = new DataFrame(o);
    f.createdTimestamp = t;
    return f;
}

/** A StateEstimationNode in a model on virtual time, and all it reported there (see {@link estimator}). */
export interface Estimator {
    node: StateEstimationNode;
    model: Model;
    time: VirtualTimeService;
    /** The frames that reached the sink. */
    out: DataFrame[];
    /** The info of each 'drop' event. */
    drops: EstimatorDrop[];
    /** The arguments of each 'reset' event: [uid, reason]. */
    resets: unknown[][];
    /** The message of each warning the model logged. */
    warnings: string[];
    /** The data logged with each warning (same index as `warnings`). */
    warningData: unknown[];
    /**
     * Set the clock to the frame's creation time (never back), push the frame from the inlet named
     * `source` and wait until the model is idle (also when the push is rejected: then it rethrows).
     */
    push: (source: string, frame: DataFrame) => Promise<void>;
    /** What the node keeps in the NodeDataService for the object `uid`. */
    stored: (uid?: string) => Promise<any>;
}

/**
 * The estimator specs' harness: `node` (or a StateEstimationNode made with these options) between
 * one inlet per name in `sources` and a sink, on the virtual clock `time`, with its drops, resets
 * and warnings collected. The caller destroys the model.
 */
export async function estimator(
    node: StateEstimationNode | StateEstimationOptions,
    sources = ['a'],
    time = new VirtualTimeService(),
): Promise<Estimator> {
    const estimation = node instanceof StateEstimationNode ? node : new StateEstimationNode(node);
    const out: DataFrame[] = [];
    const drops: EstimatorDrop[] = [];
    const resets: unknown[][] = [];
    const warnings: string[] = [];
    const warningData: unknown[] = [];
    estimation.on('drop', (_f: DataFrame, info: EstimatorDrop) => drops.push(info));
    estimation.on('reset', (...args: unknown[]) => resets.push(args));
    const model = await ModelBuilder.create()
        .withLogger((level, message, data) => {
            if (level !== 'warn') return;
            warnings.push(message);
            warningData.push(data);
        })
        .addService(time)
        .from(...sources)
        .via(estimation)
        .to(new CallbackSinkNode((f) => void out.push(f as DataFrame)))
        .build();
    const push = async (source: string, frame: DataFrame) => {
        time.setTime(Math.max(time.now(), frame.createdTimestamp));
        try {
            await model.findNodeByName(source)!.push(frame);
        } finally {
            await model.whenIdle();
        }
    };
    const stored = (uid = 'obj') => model.findDataService<NodeDataService>(NodeData)!.findData<any>(estimation.uid, uid);
    return { node: estimation, model, time, out, drops, resets, warnings, warningData, push, stored };
}
