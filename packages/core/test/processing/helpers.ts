import {
    Absolute2DPosition,
    Absolute3DPosition,
    CallbackSinkNode,
    DataFrame,
    DataObject,
    Model,
    ModelBuilder,
    Node,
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
