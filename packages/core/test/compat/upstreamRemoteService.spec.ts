import { expect } from 'chai';
import {
    CallbackSinkNode,
    CallbackSourceNode,
    DataFrame,
    DataObject,
    DataSerializer,
    InvalidFrameError,
    InvalidValueError,
    KeyValueDataService,
    Model,
    ModelBuilder,
    RemoteNode,
    RemoteNodeNotFoundError,
    RemoteService,
    RemoteServiceProxy,
    RemoteSinkNode,
    RemoteSourceNode,
    ServiceCallForbiddenError,
    ServiceNotFoundError,
} from '../../src';

/** A transport that sends nowhere: it records what its model sends (and can fail to send events). */
class RecordingService extends RemoteService {
    public pushes: { uid: string; frames: string[]; options: unknown }[] = [];
    public pulls: { uid: string; options: unknown }[] = [];
    public events: { uid: string; event: string; arg: unknown }[] = [];
    public calls: { uid: string; method: string; args: unknown[] }[] = [];
    public failEvents = false;

    public async remotePush(uid: string, frame: DataFrame | DataFrame[], options?: unknown): Promise<void> {
        this.pushes.push({ uid, frames: (Array.isArray(frame) ? frame : [frame]).map((f) => f.uid), options });
    }

    public async remotePull(uid: string, options?: unknown): Promise<void> {
        this.pulls.push({ uid, options });
    }

    public async remoteEvent(uid: string, event: string, arg: unknown): Promise<void> {
        if (this.failEvents) throw new Error('link down');
        this.events.push({ uid, event, arg });
    }

    public async remoteServiceCall(uid: string, method: string, ...args: unknown[]): Promise<unknown> {
        this.calls.push({ uid, method, args });
        return `${uid}.${method}`;
    }

    /** The protected look-ups, for the tests. */
    public wait(): string {
        return this.registerPromise(
            () => undefined,
            () => undefined,
        );
    }

    public settle(id: unknown): unknown {
        return this.getPromise(id as string);
    }
}

const rejection = (p: Promise<unknown>) =>
    p.then(
        () => undefined,
        (e) => e,
    );

describe('upstream 1.x RemoteService: what a transport hands to it and what it sends', () => {
    let models: Model[];
    beforeEach(() => (models = []));
    afterEach(async () => {
        for (const m of models) await m.destroy();
    });
    const build = async (builder: any): Promise<Model> => {
        const model = await builder.build();
        models.push(model);
        return model;
    };

    /** A model that receives frames from 'in' (a remote source) and sends to 'out' (a remote sink), behind a pulled source. */
    async function sides() {
        const service = new RecordingService();
        const received: DataFrame[] = [];
        const pulls: unknown[] = [];
        const receiving = await build(
            ModelBuilder.create()
                .addService(service)
                .from(new RemoteSourceNode({ uid: 'in', service: RecordingService }))
                .to(new CallbackSinkNode((f: DataFrame) => void received.push(f))),
        );
        let fail = false;
        const sending = await build(
            ModelBuilder.create()
                .addService(new KeyValueDataService('settings'))
                .addService(service)
                .from(
                    new CallbackSourceNode((options) => {
                        pulls.push({ ...options });
                        if (fail) throw new Error('sensor gone');
                        return new DataFrame(new DataObject('pulled'));
                    }),
                )
                .to(new RemoteSinkNode({ uid: 'out', service: RecordingService })),
        );
        return { service, received, pulls, receiving, sending, failPulls: () => (fail = true) };
    }

    it('node uids: empty, longer than 512 characters, or unknown are RemoteNodeNotFoundErrors; 512 characters are looked up', async () => {
        const { service } = await sides();
        const frame = DataSerializer.serialize(new DataFrame());
        expect(() => service.localPush('', frame)).to.throw(
            RemoteNodeNotFoundError,
            'Remote service RecordingService: A remote node uid must be a non-empty string, got ""',
        );
        expect(() => service.localPush('u'.repeat(513), frame)).to.throw(
            RemoteNodeNotFoundError,
            'A remote node uid is longer than 512 characters',
        );
        expect(() => service.localPush('u'.repeat(512), frame)).to.throw(
            RemoteNodeNotFoundError,
            `no remote node "${'u'.repeat(512)}" in this model`,
        );
    });

    it('frames: a DataFrame, a document, or an array of them arrive; an array with something else is an InvalidFrameError', async () => {
        const { service, received } = await sides();
        const a = new DataFrame(new DataObject('a'));
        service.localPush('in', a);
        service.localPush('in', [DataSerializer.serialize(new DataFrame(new DataObject('b'))), new DataFrame(new DataObject('c'))]);
        await Promise.all(models.map((m) => m.whenIdle()));
        expect(received[0]).to.equal(a);
        expect(received.map((f) => f.source!.uid)).to.deep.equal(['a', 'b', 'c']);
        expect(() =>
            service.localPush('in', [DataSerializer.serialize(new DataFrame()), DataSerializer.serialize(new DataObject('x'))]),
        ).to.throw(InvalidFrameError, 'Remote service RecordingService: node "in" received something that is not a DataFrame');
    });

    it('pulls: without options, count 1 and count 2 reach the sources before the remote node; the count is sent on as given', async () => {
        const { service, pulls } = await sides();
        service.localPull('out');
        service.localPull('out', { count: 1 });
        service.localPull('out', { count: 2 });
        await Promise.all(models.map((m) => m.whenIdle()));
        // a count of 2 pulls the source twice
        expect(pulls.map((p: any) => p.count)).to.deep.equal([undefined, 1, 2, 2]);
        expect(pulls.map((p: any) => 'count' in p)).to.deep.equal([false, true, true, true]);
        expect(() => service.localPull('out', { count: 1.5 })).to.throw(
            InvalidValueError,
            'Remote service RecordingService: pull count must be a positive integer, got 1.5',
        );
        // what the model sends: its pushes (without where they came from here) and its pulls
        expect(service.pushes.map((p) => p.uid)).to.deep.equal(['out', 'out', 'out', 'out']);
        for (const p of service.pushes) expect(p.options).to.not.have.any.keys('sourceNode', 'lastNode');
    });

    it('a pull whose sources fail is reported upstream of the remote node', async () => {
        const { service, sending, failPulls } = await sides();
        failPulls();
        const error = new Promise<any>((resolve) => sending.once('error', resolve));
        service.localPull('out');
        expect((await error).message).to.match(/sensor gone/);
    });

    it('an error that reaches a remote node is sent as { name, message }, without the stack', async () => {
        const { service, sending } = await sides();
        sending.on('error', () => undefined);
        const e = new RangeError('too far');
        (sending.findNodeByUID('out') as RemoteNode).emit('error', e);
        await sending.whenIdle();
        expect(service.events).to.have.length(1);
        expect([service.events[0].uid, service.events[0].event]).to.deep.equal(['out', 'error']);
        expect(service.events[0].arg).to.not.have.property('stack');
        expect(service.events[0].arg).to.include({ name: 'RangeError', message: 'too far' });
    });

    it('pulls of a remote source are sent with the count given, and without a count as {}', async () => {
        const { service, receiving } = await sides();
        await receiving.pull();
        await receiving.pull({ count: 3 });
        const source = receiving.findNodeByUID('in-source') as RemoteSourceNode;
        expect(await source.onPull()).to.equal(undefined);
        expect(service.pulls).to.deep.equal([
            { uid: 'in', options: {} },
            { uid: 'in', options: { count: 3 } },
            { uid: 'in', options: {} },
        ]);
    });

    it('completed events: objectUIDs optional (a copy is emitted), else strings only; other events are refused, named to 64 characters', async () => {
        const { service, sending } = await sides();
        const completed: any[] = [];
        sending.on('completed', (e) => completed.push(e));
        const uids = ['x'];
        service.localEvent('out', 'completed', { frameUID: 'f1', objectUIDs: uids });
        service.localEvent('out', 'completed', { frameUID: 'f2' });
        uids.push('changed later');
        expect(completed).to.deep.equal([
            { frameUID: 'f1', objectUIDs: ['x'] },
            { frameUID: 'f2', objectUIDs: [] },
        ]);
        for (const bad of [undefined, { frameUID: 'f', objectUIDs: 'x' }, { frameUID: 'f', objectUIDs: ['x', 1] }]) {
            expect(() => service.localEvent('out', 'completed', bad)).to.throw(
                InvalidValueError,
                'Remote service RecordingService: a completed event needs { frameUID: string, objectUIDs: string[] }',
            );
        }
        expect(() => service.localEvent('out', 'e'.repeat(100))).to.throw(InvalidValueError, new RegExp(`not ${'e'.repeat(64)}$`));
        // events that came from the remote end are not sent back; the node's own events after them are
        expect(service.events).to.deep.equal([]);
        const node = sending.findNodeByUID('out') as RemoteNode;
        sending.on('error', () => undefined);
        service.localEvent('out', 'error', { name: 'RangeError', message: 'far' });
        node.emit('completed', { frameUID: 'f3', objectUIDs: [] });
        await sending.whenIdle();
        expect(service.events).to.deep.equal([{ uid: 'out', event: 'completed', arg: { frameUID: 'f3', objectUIDs: [] } }]);
    });

    it('an event that cannot be sent is a warning of the model, naming the node and the event', async () => {
        const { service, sending } = await sides();
        const logs: unknown[][] = [];
        sending.logger = (level: string, message: string) => void logs.push([level, message]);
        service.failEvents = true;
        (sending.findNodeByUID('out') as RemoteNode).emit('completed', { frameUID: 'f', objectUIDs: [] });
        await sending.whenIdle();
        expect(logs).to.deep.include(['warn', 'Remote node "out": completed not sent']);
    });

    it('remote nodes: one per uid in a service, registering the same again is fine, the uid is free once the node is destroyed', async () => {
        const service = new RecordingService();
        const model = await ModelBuilder.create()
            .addService(service)
            .from()
            .via(new RemoteNode({ uid: 'twin' }))
            .to()
            .build();
        const twin = model.findNodeByUID('twin') as RemoteNode;
        expect(service.registerNode(twin)).to.equal(service);
        expect(() => service.registerNode(new RemoteNode({ uid: 'twin' }))).to.throw(
            InvalidValueError,
            'Remote service RecordingService: two remote nodes have the uid "twin"',
        );
        await model.destroy();
        expect(() => service.localPull('twin')).to.throw(RemoteNodeNotFoundError, 'no remote node "twin"');
        const again = new RemoteNode({ uid: 'twin' });
        expect(service.registerNode(again)).to.equal(service);
    });

    it('a remote node built outside a model needs a RemoteService', async () => {
        const e = await rejection(new RemoteNode({ uid: 'lonely' }).emitAsync('build'));
        expect(e).to.be.instanceOf(ServiceNotFoundError);
        expect(e.message).to.equal('Remote node "lonely" needs a RemoteService in its model (addService)');
    });

    it('answers: each request id settles once; a long unknown id is named by its first 64 characters', async () => {
        const service = new RecordingService();
        const id = service.wait();
        expect(service.settle(id)).to.have.keys('resolve', 'reject');
        expect(() => service.settle(id)).to.throw(InvalidValueError, `no service call is waiting for the answer ${id}`);
        expect(() => service.settle('i'.repeat(100))).to.throw(InvalidValueError, new RegExp(`answer ${'i'.repeat(64)}$`));
    });

    describe('service calls from the remote end', () => {
        it('find a service by uid, name or data type; refuse an empty method name and a service outside any model', async () => {
            const { service } = await sides();
            expect(await service.localServiceCall('DataObject', 'count')).to.equal(0);
            expect(await service.localServiceCall('settings', 'count')).to.equal(0);
            const e = await rejection(service.localServiceCall('settings', ''));
            expect(e).to.be.instanceOf(ServiceCallForbiddenError);
            expect(e.message).to.equal('Remote service RecordingService: A method name must be a non-empty string, got ""');
            const alone = new RecordingService();
            const refused = await rejection(alone.localServiceCall('settings', 'count'));
            expect(refused).to.be.instanceOf(ServiceCallForbiddenError);
            expect(refused.message).to.equal('Remote service RecordingService: no service "settings" can be called remotely');
        });
    });

    describe('RemoteServiceProxy', () => {
        it('takes an options object with a uid that is a non-empty string, and forwards a Service only', () => {
            for (const options of [null, 'settings']) {
                expect(() => new RemoteServiceProxy(options as any)).to.throw(
                    InvalidValueError,
                    'RemoteServiceProxy takes { uid?, service? }',
                );
            }
            expect(() => new RemoteServiceProxy({ uid: '' })).to.throw(
                InvalidValueError,
                'RemoteServiceProxy uid must be a non-empty string, got ""',
            );
            expect(new RemoteServiceProxy({ uid: 'remote-settings' }).uid).to.equal('remote-settings');
            expect(new RemoteServiceProxy().uid).to.be.a('string').and.not.equal('');
            expect(() => new RemoteServiceProxy().wrap({} as any)).to.throw(
                InvalidValueError,
                'RemoteServiceProxy forwards a Service, got [object Object]',
            );
        });

        it("calls go to the proxy's uid through the model's remote service; other properties are the service's own, its methods bound", async () => {
            const service = new RecordingService();
            const local = new KeyValueDataService('settings');
            const model = await build(
                ModelBuilder.create()
                    .addService(service)
                    .addService(local, new RemoteServiceProxy({ uid: 'remote-settings', service: RecordingService }))
                    .from()
                    .to(),
            );
            const proxied = model.findDataService<KeyValueDataService>('settings')!;
            expect(await proxied.setValue('a', 1)).to.equal('remote-settings.setValue');
            expect(service.calls).to.deep.equal([{ uid: 'remote-settings', method: 'setValue', args: ['a', 1] }]);
            expect(proxied.dataType).to.equal(local.dataType);
            const seen: string[] = [];
            const on = proxied.on;
            on('custom', (x: string) => void seen.push(x));
            const emit = proxied.emit;
            emit('custom', 'detached');
            expect(seen).to.deep.equal(['detached']);
        });

        it('without a remote service in the model, or outside any model, a call rejects with a ServiceNotFoundError', async () => {
            const model = await build(
                ModelBuilder.create()
                    .addService(new KeyValueDataService('settings'), new RemoteServiceProxy({ service: RecordingService }))
                    .from()
                    .to(),
            );
            const e = await rejection(model.findDataService<KeyValueDataService>('settings')!.getValue('a'));
            expect(e).to.be.instanceOf(ServiceNotFoundError);
            expect(e.message).to.equal('RemoteServiceProxy of KeyValueDataService: the model has no RecordingService (addService)');
            const outside = new RemoteServiceProxy().wrap(new KeyValueDataService('loose')) as unknown as KeyValueDataService;
            const f = await rejection(outside.getValue('a'));
            expect(f).to.be.instanceOf(ServiceNotFoundError);
            expect(f.message).to.equal('RemoteServiceProxy of KeyValueDataService: the model has no RemoteService (addService)');
        });
    });

    it('a remote node forwards the frames a remote sink pushes, with the push options but where they came from', async () => {
        const { service, sending } = await sides();
        await sending.push(new DataFrame(new DataObject('pushed')), { custom: 1 } as any);
        await sending.whenIdle();
        expect(service.pushes).to.have.length(1);
        expect(service.pushes[0].uid).to.equal('out');
        expect(service.pushes[0].options).to.deep.equal({ custom: 1 });
    });
});
