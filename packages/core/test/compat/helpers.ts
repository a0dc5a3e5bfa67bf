import { CallbackSinkNode, DataFrame, MergeNode, Model, ModelBuilder, VirtualTimeService } from '../../src';

/** A model from two named inputs (`a`, `b`) through a merge node to a sink, on virtual time. */
export async function mergeModel(node: MergeNode): Promise<{ model: Model; time: VirtualTimeService; out: DataFrame[] }> {
    const time = new VirtualTimeService();
    const out: DataFrame[] = [];
    const model = await ModelBuilder.create()
        .addService(time)
        .from('a', 'b')
        .via(node)
        .to(new CallbackSinkNode((f) => void out.push(f as DataFrame)))
        .build();
    return { model, time, out };
}
