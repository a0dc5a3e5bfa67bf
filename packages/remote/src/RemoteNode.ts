import { DataFrame, Node, NodeOptions, PullOptions, PushOptions, SourceNode, SourceNodeOptions } from '@openhps/core';
import type { RemoteEndpoint, RemoteNodeHandler } from './RemoteEndpoint';
import { RemoteError } from './errors';
import { toWireError } from './values';

/** Options of a {@link RemoteNode}. */
export interface RemoteNodeOptions extends NodeOptions {
    /** The link to the remote model (an MQTTClient, SocketClient or SocketServer). */
    transport: RemoteEndpoint;
    /** The uid both ends agree on (the topic key). Default this node's uid. */
    remoteUID?: string;
    /** Forward `completed` and `error` events that reach this node to the remote end. Default true. */
    forwardEvents?: boolean;
    /**
     * The endpoint id of the remote model (default the transport's `peer`): pushes and pulls go
     * to it only, only its acknowledgements and events are accepted.
     */
    remoteEndpoint?: string;
}

/**
 * The link machinery shared by {@link RemoteNode} and {@link RemoteSourceNode}.
 * @internal
 */
class RemoteBinding {
    public emittingRemote = false;
    constructor(
        private node: Node<any, any>,
        private options: RemoteNodeOptions,
        handler: RemoteNodeHandler,
    ) {
        const transport = options.transport;
        node.on('build', () => {
            transport.adoptTimeService(node.model?.timeService);
            return transport.registerNode(this.key, handler, options.remoteEndpoint ?? transport.endpointOptions.peer);
        });
        node.on('destroy', () => transport.unregisterNode(this.key));
        if (options.forwardEvents !== false) {
            for (const event of ['completed', 'error']) {
                node.on(event, (payload: unknown) => {
                    if (this.emittingRemote) return; // an event that came from the remote end
                    transport.sendEvent(this.key, event, event === 'error' ? { __error: toWireError(payload) } : payload);
                });
            }
        }
    }

    public get key(): string {
        return this.options.remoteUID ?? this.node.uid;
    }

    /** Send every frame over the link and wait until the remote end handled it. */
    public async push(frame: DataFrame | DataFrame[]): Promise<void> {
        const frames = Array.isArray(frame) ? frame : [frame];
        await Promise.all(frames.map((f) => this.options.transport.pushFrame(this.key, f, this.options.remoteEndpoint)));
    }

    /** Ask the remote end to pull (its sources answer with pushes that come back over the link). */
    public async pull(options: PullOptions): Promise<void> {
        await this.options.transport.request('pull', this.key, {
            ...(options.count !== undefined ? { count: options.count } : {}),
            ...(this.options.remoteEndpoint !== undefined ? { to: this.options.remoteEndpoint } : {}),
        });
    }

    /** Emit an event that came from the remote end upstream here, without sending it back. */
    public emitRemote(event: string, payload: unknown): void {
        if (event !== 'completed' && event !== 'error') return;
        this.emittingRemote = true;
        try {
            this.node.emitUpstream(event, event === 'error' && !(payload instanceof Error) ? new RemoteError(String(payload)) : payload);
        } finally {
            this.emittingRemote = false;
        }
    }
}

/**
 * A node that stands for a node of a remote model. Both ends create a remote node with the same
 * uid (or `remoteUID`) on a shared transport:
 * - a push to it is sent over the link and resolves only when the remote end acknowledges that
 *   its node handled the frame (the nodes after it there accepted it); an error there rejects
 *   the local push with a `NodeError` (of this node) whose `cause` is a {@link RemoteError};
 * - a pull is forwarded to the remote end (and to this node's own inlets);
 * - frames pushed by the remote end come out of this node's outlets (the acknowledgement waits
 *   for them);
 * - `completed` and `error` events that reach one end travel to the other and are emitted
 *   upstream there, so a sink's `completed` reaches the model that pushed the frame.
 * Pushes are idempotent by frame uid at the receiver (a re-sent frame is handled once).
 *
 * @example
 * ```ts
 * const mqtt = new MQTTClient({ url: 'mqtt://127.0.0.1:1883' });
 * const model = await ModelBuilder.create()
 *   .from()
 *   .to(new RemoteNode({ uid: 'fusion', transport: mqtt }))
 *   .build();
 * ```
 */
export class RemoteNode<In extends DataFrame = DataFrame, Out extends DataFrame = In> extends Node<In, Out> implements RemoteNodeHandler {
    declare public options: RemoteNodeOptions;
    private _binding: RemoteBinding;

    /** @param options the transport, the shared uid, node options */
    constructor(options: RemoteNodeOptions) {
        super(options);
        this._binding = new RemoteBinding(this, options, this);
    }

    /** The transport of this node. */
    public get transport(): RemoteEndpoint {
        return this.options.transport;
    }

    /** The uid both ends agree on. */
    public get remoteUID(): string {
        return this._binding.key;
    }

    protected handlePush(frame: In | In[]): Promise<void> {
        return this._binding.push(frame);
    }

    protected async handlePull(options: PullOptions): Promise<void> {
        await Promise.all([this._binding.pull(options), super.handlePull(options)]);
    }

    /** @internal a frame pushed by the remote end */
    public onRemotePush(frame: DataFrame, from: string): Promise<void> {
        const work = this.forwardAndWait(frame as unknown as Out, { remote: from } as PushOptions);
        return this.model ? this.model.track(work) : work;
    }

    /** @internal a pull from the remote end: pull the nodes before this one */
    public onRemotePull(count: number | undefined): Promise<void> {
        const work = super.handlePull(count !== undefined ? { count } : {});
        return this.model ? this.model.track(work) : work;
    }

    /** @internal an event from the remote end */
    public onRemoteEvent(event: string, payload: unknown): void {
        this._binding.emitRemote(event, payload);
    }
}

/**
 * A remote node at the end of a local flow: `.to(new RemoteSinkNode({ uid, transport }))`. It is
 * a {@link RemoteNode}; the name says that frames leave here for the remote model (whose
 * {@link RemoteSourceNode} with the same uid lets them in), and `completed`/`error` come back.
 */
export class RemoteSinkNode<In extends DataFrame = DataFrame> extends RemoteNode<In, In> {}

/** Options of a {@link RemoteSourceNode}. */
export interface RemoteSourceNodeOptions extends SourceNodeOptions {
    /** The link to the remote model. */
    transport: RemoteEndpoint;
    /** The uid both ends agree on. Default this node's uid. */
    remoteUID?: string;
    /** Forward `completed` and `error` events that reach this node to the remote end. Default true. */
    forwardEvents?: boolean;
    /** The endpoint id of the remote model (see {@link RemoteNodeOptions.remoteEndpoint}). */
    remoteEndpoint?: string;
}

/**
 * A source whose frames come from a remote model (its {@link RemoteSinkNode} or
 * {@link RemoteNode} with the same uid): `.from(new RemoteSourceNode({ uid, transport }))`.
 * A pull of this source (`model.pull()`) is sent to the remote end, whose sources answer with
 * frames that arrive here; the pull resolves after they were handled. The remote end's push is
 * acknowledged once the nodes after this source handled the frame, and their errors reject it.
 * `completed` and `error` events that reach this source go back to the remote end.
 */
export class RemoteSourceNode<Out extends DataFrame = DataFrame> extends SourceNode<Out> implements RemoteNodeHandler {
    declare public options: RemoteSourceNodeOptions;
    private _binding: RemoteBinding;

    /** @param options the transport, the shared uid, source options */
    constructor(options: RemoteSourceNodeOptions) {
        super(undefined, options);
        this._binding = new RemoteBinding(this, options as RemoteNodeOptions, this);
    }

    /** The transport of this node. */
    public get transport(): RemoteEndpoint {
        return this.options.transport;
    }

    /** The uid both ends agree on. */
    public get remoteUID(): string {
        return this._binding.key;
    }

    /** Forward the pull to the remote end; the frames arrive as pushes, so this resolves undefined. */
    public async onPull(options?: PullOptions): Promise<Out | undefined> {
        await this._binding.pull(options ?? {});
        return undefined;
    }

    protected async handlePush(frame: Out | Out[], options: PushOptions): Promise<void> {
        if (Array.isArray(frame)) await Promise.all(frame.map((f) => this.prepare(f)));
        else await this.prepare(frame);
        await this.forwardAndWait(frame, options);
    }

    /** @internal a frame pushed by the remote end */
    public onRemotePush(frame: DataFrame, from: string): Promise<void> {
        return this.push(frame as Out, { remote: from });
    }

    /** @internal a pull from the remote end: a source has nothing upstream */
    public async onRemotePull(): Promise<void> {
        return undefined;
    }

    /** @internal an event from the remote end */
    public onRemoteEvent(event: string, payload: unknown): void {
        this._binding.emitRemote(event, payload);
    }
}
