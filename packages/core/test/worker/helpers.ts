import { CallbackSinkNode, DataFrame, Model, ModelBuilder, Node, Service } from '../../src';

/** A sink that records frames, and a promise for the moment it has received `count` of them. */
export function collector(count: number): { sink: CallbackSinkNode; frames: DataFrame[]; done: Promise<DataFrame[]> } {
    const frames: DataFrame[] = [];
    let resolve!: (f: DataFrame[]) => void;
    const done = new Promise<DataFrame[]>((r) => (resolve = r));
    const sink = new CallbackSinkNode((f) => {
        for (const frame of Array.isArray(f) ? f : [f]) frames.push(frame);
        if (frames.length >= count) resolve(frames);
    });
    if (count === 0) resolve(frames);
    return { sink, frames, done };
}

/** A promise for the next `count` payloads of an event. */
export function events<T = unknown>(
    emitter: { on(event: string, l: (...a: any[]) => unknown): unknown },
    event: string,
    count = 1,
): Promise<T[]> {
    const seen: T[] = [];
    return new Promise((resolve) => {
        emitter.on(event, (payload: T) => {
            seen.push(payload);
            if (seen.length === count) resolve(seen);
        });
    });
}

/**
 * The model most worker specs build: the model's inlet, then `worker`, then a sink that records
 * frames (resolving `done` once it has `count` of them), with the given main-thread services.
 */
export async function workerModel(
    worker: Node<any, any>,
    options: { count?: number; services?: Service[] } = {},
): Promise<{ model: Model<any, any>; sink: CallbackSinkNode; frames: DataFrame[]; done: Promise<DataFrame[]> }> {
    const { sink, frames, done } = collector(options.count ?? 0);
    const builder = ModelBuilder.create();
    for (const service of options.services ?? []) builder.addService(service);
    const model = await builder.from().via(worker).to(sink).build();
    return { model, sink, frames, done };
}
