/**
 * Upstream OpenHPS 1.x's remote nodes: the {@link RemoteNode}, {@link RemoteSourceNode} and
 * {@link RemoteSinkNode} that send frames, pulls and events through a model's
 * {@link RemoteService} (see remote.ts).
 *
 * @module compat/remoteNodes
 */
import { DataFrame } from '../data/DataFrame';
import { Node } from '../graph/Node';
import { NodeOptions, PullOptions, PushOptions } from '../graph/options';
import { ModelBuilder } from '../model/ModelBuilder';
import { SinkNode, SinkNodeOptions } from '../nodes/SinkNode';
import { SourceNode, SourceNodeOptions } from '../nodes/SourceNode';
import { serializeError } from '../services/ServiceCall';
import { ServiceNotFoundError } from '../utils/errors';
import { generateUUID } from '../utils/uuid';
import { RemoteService, RemoteServiceClass } from './remote';

/** Options of a {@link RemoteNode}. */
export interface RemoteNodeOptions<S extends RemoteService = RemoteService> extends NodeOptions {
    /** The class of the model's remote service to use (the first service of it). Default any RemoteService. */
    service?: RemoteServiceClass<S>;
}

/**
 * A node that stands for the node of the same uid in a remote model (upstream's `RemoteNode`),
 * through the model's {@link RemoteService}: frames pushed into it and pulls that reach it are
 * sent there; frames that come from there are pushed into the nodes after it; `completed` and
 * `error` events that reach it are sent there (an error as `{ name, message }`, without its
 * stack), and theirs are emitted upstream from it here.
 *
 * @example
 * ```ts
 * // a processing step that runs in another model: send to 'in', receive from 'out'
 * ModelBuilder.create().addService(new MyTransport())
 *   .from().via(new RemoteNode({ uid: 'in', service: MyTransport }))
 *   .via(new RemoteNode({ uid: 'out', service: MyTransport })).to(sink).build();
 * ```
 */
export class RemoteNode<In extends DataFrame = DataFrame, Out extends DataFrame = In, S extends RemoteService = RemoteService> extends Node<
    In,
    Out
> {
    declare public options: RemoteNodeOptions<S>;
    /** The remote service (found when the node builds). */
    protected service?: S;
    /** The remote sink or source node this node belongs to, if any. */
    public readonly proxyNode?: Node<any, any>;
    private _fromRemote = false;

    /**
     * @param options the uid both ends agree on and the class of the remote service
     * @param proxyNode the remote sink or source node that made this node
     */
    constructor(options: RemoteNodeOptions<S> = {}, proxyNode?: Node<any, any>) {
        super(options);
        this.proxyNode = proxyNode;
        this.once('build', () => this.connect());
        for (const event of ['completed', 'error'] as const) {
            this.on(event, (payload: unknown) => {
                if (this._fromRemote || !this.service) return;
                const arg = event === 'error' ? serializeError(payload, false) : payload;
                this.service
                    .remoteEvent(this.uid, event, arg)
                    .catch((e) => this.model?.logger('warn', `Remote node "${this.uid}": ${event} not sent`, e));
            });
        }
    }

    /** Find the model's remote service and register with it. */
    private connect(): void {
        const type = (this.options.service ?? RemoteService) as RemoteServiceClass<S>;
        const service = this.model?.findService<S>(type);
        if (service === undefined)
            throw new ServiceNotFoundError(`Remote node "${this.uid}" needs a ${type.name} in its model (addService)`);
        this.service = service;
        service.registerNode(this);
    }

    /** Send the frame to the remote node (resolves once it is sent). */
    protected async handlePush(frame: In | In[], options: PushOptions): Promise<void> {
        // where the frame came from in this model is no business of the remote end
        const sent: PushOptions = { ...options };
        delete sent.sourceNode;
        delete sent.lastNode;
        await this.service!.remotePush(this.uid, frame, sent);
    }

    /** Send the pull to the remote node. */
    protected async handlePull(options: PullOptions): Promise<void> {
        await this.service!.remotePull(this.uid, options.count === undefined ? {} : { count: options.count });
    }

    /** Push frames that came from the remote node into the nodes after this one. @internal */
    public onLocalPush(frame: DataFrame | DataFrame[]): void {
        this.forward(frame as Out | Out[]);
    }

    /** Pull the nodes before this one for the remote node. @internal */
    public onLocalPull(options: PullOptions): void {
        // a failed pull is reported (once) by the node whose pull failed: nothing is left to tell here
        super.handlePull(options).catch(() => undefined);
    }

    /** Emit an event of the remote node upstream from this one (without sending it back). @internal */
    public onLocalEvent(event: 'completed' | 'error', payload: unknown): void {
        this._fromRemote = true;
        try {
            this.emitUpstream(event, payload);
        } finally {
            this._fromRemote = false;
        }
    }
}

/**
 * The remote node of a remote sink or source (`host`, uid `<uid>-sink` / `<uid>-source`): made with
 * the host's options under `uid`, and, when the host builds, linked after (sink) or before (source)
 * it and added to the model's private node list, then built.
 */
function remoteNodeOf<S extends RemoteService>(
    host: Node<any, any>,
    uid: string,
    options: RemoteNodeOptions<S> & { type?: new (options: RemoteNodeOptions<S>, proxyNode?: Node<any, any>) => RemoteNode<any, any, S> },
    direction: 'to' | 'from',
): RemoteNode<any, any, S> {
    const remote = new (options.type ?? RemoteNode)({ ...options, uid, name: undefined }, host) as RemoteNode<any, any, S>;
    host.once('build', async (builder: ModelBuilder) => {
        if (direction === 'to') host._link(remote);
        else remote._link(host);
        (host.model as unknown as { _nodes: Node<any, any>[] })._nodes.push(remote);
        remote.model = host.model;
        await remote.emitAsync('build', builder);
    });
    return remote;
}

/** Options of a {@link RemoteSinkNode}. */
export interface RemoteSinkNodeOptions<S extends RemoteService = RemoteService> extends SinkNodeOptions, RemoteNodeOptions<S> {
    /** The class of the remote node it sends through. Default {@link RemoteNode}. */
    type?: new (options: RemoteNodeOptions<S>, proxyNode?: Node<any, any>) => RemoteNode<any, any, S>;
}

/**
 * A sink whose frames go to the node of the same uid in a remote model (upstream's
 * `RemoteSinkNode`): the sink itself has the uid `<uid>-sink`, and the {@link RemoteNode} it
 * sends through (uid `<uid>`) joins the model when it is built. Events of the remote end
 * arrive upstream of the sink.
 *
 * @example
 * ```ts
 * ModelBuilder.create().addService(new MyTransport()).from()
 *   .to(new RemoteSinkNode({ uid: '/api/v1/positions', service: MyTransport })).build();
 * ```
 */
export class RemoteSinkNode<In extends DataFrame = DataFrame, S extends RemoteService = RemoteService> extends SinkNode<In> {
    /** The remote node the frames go through. */
    public readonly remoteNode: RemoteNode<In, In, S>;

    constructor(options: RemoteSinkNodeOptions<S> = {}) {
        const uid = options.uid ?? generateUUID();
        super({ ...options, uid: `${uid}-sink` });
        this.remoteNode = remoteNodeOf(this, uid, options, 'to');
    }

    /** Send the frame to the remote node. */
    public onPush(frame: In | In[], options?: PushOptions): Promise<void> {
        return this.remoteNode.push(frame, { ...options, lastNode: this.uid });
    }
}

/** Options of a {@link RemoteSourceNode}. */
export interface RemoteSourceNodeOptions<S extends RemoteService = RemoteService> extends SourceNodeOptions, RemoteNodeOptions<S> {
    /** The class of the remote node it receives from. Default {@link RemoteNode}. */
    type?: new (options: RemoteNodeOptions<S>, proxyNode?: Node<any, any>) => RemoteNode<any, any, S>;
}

/**
 * A source of the frames the node of the same uid in a remote model sends (upstream's
 * `RemoteSourceNode`): the source itself has the uid `<uid>-source`, and the {@link RemoteNode}
 * it receives from (uid `<uid>`) joins the model, before it, when it is built. A pull of the
 * source is sent to the remote end; `completed` and `error` events that reach the source go
 * there too.
 *
 * @example
 * ```ts
 * ModelBuilder.create().addService(new MyTransport())
 *   .from(new RemoteSourceNode({ uid: '/api/v1/positions', service: MyTransport }))
 *   .to(new CallbackSinkNode((frame) => console.log(frame.source?.position))).build();
 * ```
 */
export class RemoteSourceNode<Out extends DataFrame = DataFrame, S extends RemoteService = RemoteService> extends SourceNode<Out> {
    /** The remote node the frames come from. */
    public readonly remoteNode: RemoteNode<Out, Out, S>;

    constructor(options: RemoteSourceNodeOptions<S> = {}) {
        const uid = options.uid ?? generateUUID();
        super(options.source, { ...options, uid: `${uid}-source` });
        this.remoteNode = remoteNodeOf(this, uid, options, 'from');
    }

    /** Send the pull to the remote node; its frames arrive as pushes, so this resolves undefined. */
    public async onPull(options?: PullOptions): Promise<undefined> {
        await this.remoteNode.pull(options?.count === undefined ? {} : { count: options.count });
        return undefined;
    }
}
