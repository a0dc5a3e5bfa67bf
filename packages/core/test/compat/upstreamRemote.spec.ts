import { expect } from 'chai';
import { EventEmitter } from 'events';
import {
    Absolute2DPosition,
    CallbackNode,
    CallbackSinkNode,
    DataFrame,
    DataObject,
    DataSerializer,
    GraphValidationError,
    InvalidFrameError,
    InvalidValueError,
    KeyValueDataService,
    Model,
    ModelBuilder,
    RemoteNode,
    RemoteNodeNotFoundError,
    RemotePushOptions,
    RemoteService,
    RemoteServiceProxy,
    RemoteSinkNode,
    RemoteSourceNode,
    ServiceCallForbiddenError,
    deserializeError,
    serializeError,
} from '../../src';

/** Everything that crosses the fake wire is JSON text, as over a real transport. */
const wire = <T>(value: T): T => (value === undefined ? value : JSON.parse(JSON.stringify(value)));

/**
 * An in-process transport between two models ("sides") over one EventEmitter: frames cross as
 * DataSerializer documents, events and service calls as JSON, a rejected call as { name, message }.
 */
class BusService extends RemoteService {
    public sent: { kind: string; uid: string; detail?: unknown }[] = [];

    constructor(
        private bus: EventEmitter,
        private side: string,
    ) {
        super();
        bus.on('push', (from, uid, json) => from !== side && this.localPush(uid, json));
        bus.on('pull', (from, uid, options) => from !== side && this.localPull(uid, options));
        bus.on('event', (from, uid, event, arg) => from !== side && this.localEvent(uid, event, arg));
        bus.on('call', (from, id, uid, method, args) => {
            if (from === side) return;
            this.localServiceCall(uid, method, ...args).then(
                (result) => bus.emit('answer', side, id, wire({ result })),
                (e) => bus.emit('answer', side, id, wire({ error: serializeError(e, false) })),
            );
        });
        bus.on('answer', (from, id, answer) => {
            if (from === side) return;
            const promise = this.getPromise(id);
            if (answer.error) promise.reject(deserializeError(answer.error));
            else promise.resolve(answer.result);
        });
    }

    public async remotePush<T extends DataFrame | DataFrame[]>(uid: string, frame: T, _options?: RemotePushOptions): Promise<void> {
        this.sent.push({ kind: 'push', uid });
        this.bus.emit('push', this.side, uid, wire(DataSerializer.serialize(frame)));
    }

    public async remotePull(uid: string, options?: { count?: number }): Promise<void> {
        this.sent.push({ kind: 'pull', uid, detail: options });
        this.bus.emit('pull', this.side, uid, wire(options));
    }

    public async remoteEvent(uid: string, event: string, arg: unknown): Promise<void> {
        this.sent.push({ kind: 'event', uid, detail: event });
        this.bus.emit('event', this.side, uid, event, wire(arg));
    }

    public remoteServiceCall(uid: string, method: string, ...args: any[]): Promise<any> {
        return new Promise((resolve, reject) => {
            const id = this.registerPromise(resolve, reject);
            this.bus.emit('call', this.side, id, uid, method, wire(args));
        });
    }

    /** The protected settlement look-up, for the tests. */
    public settle(id: string): unknown {
        return this.getPromise(id);
    }
}

/** Resolves with the first frame a sink receives. */
function nextFrame(sink: CallbackSinkNode): Promise<DataFrame> {
    return new Promise((resolve) => {
        (sink as any).callback = (frame: DataFrame) => resolve(frame);
    });
}

describe('upstream 1.x remote transport layer: RemoteService and its nodes (issue 21)', () => {
    let bus: EventEmitter;
    let models: Model[];
    beforeEach(() => {
        bus = new EventEmitter();
        models = [];
    });
    afterEach(async () => {
        for (const m of models) await m.destroy();
    });
    const build = async (builder: ModelBuilder): Promise<Model> => {
        const model = await builder.build();
        models.push(model);
        return model;
    };

    it('a push into a remote sink reaches the remote source of the same uid in the other model, with its objects', async () => {
        const received = new CallbackSinkNode();
        const server = await build(
            ModelBuilder.create()
                .addService(new BusService(bus, 'server'))
                .from(new RemoteSourceNode({ uid: 'positions', service: BusService }))
                .to(received) as ModelBuilder,
        );
        const client = await build(
            ModelBuilder.create()
                .addService(new BusService(bus, 'client'))
                .from()
                .to(new RemoteSinkNode({ uid: 'positions', service: BusService })) as ModelBuilder,
        );
        expect(client.findNodeByUID('positions-sink')).to.be.instanceOf(RemoteSinkNode);
        expect(client.findNodeByUID('positions')).to.be.instanceOf(RemoteNode);
        expect(server.findNodeByUID('positions-source')).to.be.instanceOf(RemoteSourceNode);
        expect(server.findNodeByUID('positions')).to.be.instanceOf(RemoteNode);

        const phone = new DataObject('phone');
        phone.setPosition(new Absolute2DPosition(3, 4));
        const frame = new DataFrame(phone);
        const arrived = nextFrame(received);
        await client.push(frame);
        const got = await arrived;
        expect(got).to.not.equal(frame); // it crossed the wire
        expect(got.uid).to.equal(frame.uid);
        expect(got.source!.uid).to.equal('phone');
        expect(got.source!.getPosition()!.toVector3().toArray()).to.deep.equal([3, 4, 0]);
    });

    it('remote processing nodes: the frame goes to the other model and comes back processed, in order of the uids', async () => {
        const back = new CallbackSinkNode();
        await build(
            ModelBuilder.create()
                .addService(new BusService(bus, 'server'))
                .from(new RemoteSourceNode({ uid: 'in', service: BusService }))
                .via(new CallbackNode((frame: DataFrame) => void frame.addObject(new DataObject('abc'))))
                .to(new RemoteSinkNode({ uid: 'out', service: BusService })) as ModelBuilder,
        );
        const clientService = new BusService(bus, 'client');
        const client = await build(
            ModelBuilder.create()
                .addService(clientService)
                .from()
                .via(new RemoteNode({ uid: 'in', service: BusService }))
                .via(new RemoteNode({ uid: 'out', service: BusService }))
                .to(back) as ModelBuilder,
        );
        const frame = new DataFrame(new DataObject('phone'));
        const arrived = nextFrame(back);
        await client.push(frame);
        const got = await arrived;
        expect(got.uid).to.equal(frame.uid);
        expect(got.getObjectByUID('abc')).to.be.instanceOf(DataObject);
        expect(clientService.sent.filter((s) => s.kind === 'push').map((s) => s.uid)).to.deep.equal(['in']);
    });

    it('a pull of a remote source is sent to the other model and pulls the nodes before its remote sink', async () => {
        const serverService = new BusService(bus, 'server');
        const server = await build(
            ModelBuilder.create()
                .addService(serverService)
                .from(new RemoteSourceNode({ uid: 'feed', service: BusService }))
                .to(new CallbackSinkNode()) as ModelBuilder,
        );
        let pulled = 0;
        const client = await build(
            ModelBuilder.create()
                .addService(new BusService(bus, 'client'))
                .from()
                .to(new RemoteSinkNode({ uid: 'feed', service: BusService })) as ModelBuilder,
        );
        const spy = client.findNodeByUID('feed-sink')!;
        const original = spy.pull.bind(spy);
        spy.pull = (options) => {
            pulled++;
            return original(options);
        };
        await server.pull({ count: 2 });
        expect(serverService.sent).to.deep.include({ kind: 'pull', uid: 'feed', detail: { count: 2 } });
        expect(pulled).to.equal(1);
    });

    it("a service behind a RemoteServiceProxy: calls go to the other model's service and resolve with its result", async () => {
        const remoteSettings = new KeyValueDataService('settings');
        await build(ModelBuilder.create().addService(new BusService(bus, 'server')).addService(remoteSettings).from().to() as ModelBuilder);
        const client = await build(
            ModelBuilder.create()
                .addService(new BusService(bus, 'client'))
                .addService(new KeyValueDataService('settings'), new RemoteServiceProxy({ service: BusService, uid: 'settings' }))
                .from()
                .to() as ModelBuilder,
        );
        const settings = client.findDataService<KeyValueDataService>('settings')!;
        expect(settings).to.be.instanceOf(KeyValueDataService);
        expect(settings.uid).to.equal('settings');
        expect(await settings.setValue('abc', '123')).to.equal('123');
        expect(await remoteSettings.getValue('abc')).to.equal('123');
        expect(await settings.getValue('abc')).to.equal('123');
        expect(await settings.count()).to.equal(1);
        expect(await settings.driver.findByUID('abc')).to.equal(undefined); // nothing stored locally
        // the remote error comes back as the call's rejection (name and message)
        const err = await settings.getValue('').then(
            () => undefined,
            (e) => e,
        );
        expect(err).to.be.instanceOf(Error);
        expect(err.name).to.equal('InvalidValueError');
        expect(err.message).to.equal('KeyValueDataService: the key must be a non-empty string (got )');
    });

    it("an error in the other model reaches this model's error event as a new Error with the remote name and message", async () => {
        const thrown = new Error('boom');
        const server = await build(
            ModelBuilder.create()
                .addService(new BusService(bus, 'server'))
                .from(new RemoteSourceNode({ uid: 'in', service: BusService }))
                .via(
                    new CallbackNode(() => {
                        throw thrown;
                    }),
                )
                .to(new CallbackSinkNode()) as ModelBuilder,
        );
        server.on('error', () => undefined);
        const client = await build(
            ModelBuilder.create()
                .addService(new BusService(bus, 'client'))
                .from()
                .to(new RemoteSinkNode({ uid: 'in', service: BusService })) as ModelBuilder,
        );
        const error = new Promise<Error>((resolve) => client.once('error', resolve));
        await client.push(new DataFrame());
        const e = await error;
        expect(e).to.not.equal(thrown);
        expect(e.name).to.equal('NodeError');
        expect(e.message).to.match(/failed on frame .*: boom$/);
        expect(e.stack).to.not.include('Caused by'); // the remote NodeError's stack (with its cause) stayed there
    });

    it('completed events of the other model come back upstream of the remote sink', async () => {
        await build(
            ModelBuilder.create()
                .addService(new BusService(bus, 'server'))
                .from(new RemoteSourceNode({ uid: 'in', service: BusService }))
                .to(new CallbackSinkNode()) as ModelBuilder,
        );
        const client = await build(
            ModelBuilder.create()
                .addService(new BusService(bus, 'client'))
                .from()
                .to(new RemoteSinkNode({ uid: 'in', service: BusService, completedEvent: false })) as ModelBuilder,
        );
        const frame = new DataFrame(new DataObject('phone'));
        const completed = new Promise<any>((resolve) => client.once('completed', resolve));
        await client.push(frame);
        expect(await completed).to.deep.equal({ frameUID: frame.uid, objectUIDs: ['phone'] });
    });

    describe('untrusted input from the transport', () => {
        let service: BusService;
        beforeEach(async () => {
            service = new BusService(bus, 'server');
            await build(
                ModelBuilder.create()
                    .addService(service)
                    .addService(new KeyValueDataService('settings'))
                    .from(new RemoteSourceNode({ uid: 'in', service: BusService }))
                    .to(new CallbackSinkNode()) as ModelBuilder,
            );
        });

        for (const method of ['constructor', '__proto__', 'emit', 'on', 'setUID', 'driver', 'dataType', '_events', 'hasOwnProperty']) {
            it(`a service call of ${method} (not a public method of the service) is refused`, async () => {
                const e = await service.localServiceCall('settings', method).then(
                    () => undefined,
                    (x) => x,
                );
                expect(e).to.be.instanceOf(ServiceCallForbiddenError);
                expect(e.message).to.equal(`Method ${method} of service KeyValueDataService cannot be called remotely`);
            });
        }

        it('a service call of an unknown service, of a remote service itself, or without a string uid is refused', async () => {
            const refused = (uid: any, method: string) =>
                service.localServiceCall(uid, method).then(
                    () => 'called',
                    (e) => `${e.name}: ${e.message}`,
                );
            expect(await refused('nope', 'findAll')).to.equal(
                'ServiceCallForbiddenError: Remote service BusService: no service "nope" can be called remotely',
            );
            expect(await refused('BusService', 'remotePush')).to.equal(
                'ServiceCallForbiddenError: Remote service BusService: no service "BusService" can be called remotely',
            );
            expect(await refused({ toString: () => 'settings' }, 'findAll')).to.equal(
                'ServiceCallForbiddenError: Remote service BusService: A service uid must be a non-empty string, got object',
            );
            expect(await refused('settings', 'setValue')).to.not.equal('called'); // a key is needed: the method's own error
            expect(await service.localServiceCall('settings', 'count')).to.equal(0);
        });

        it('a push, pull or event for an unknown node uid is a RemoteNodeNotFoundError', () => {
            const frame = DataSerializer.serialize(new DataFrame());
            expect(() => service.localPush('ghost', frame)).to.throw(RemoteNodeNotFoundError, 'no remote node "ghost" in this model');
            expect(() => service.localPull('in-source')).to.throw(RemoteNodeNotFoundError, 'no remote node "in-source"');
            expect(() => service.localEvent('ghost', 'completed', { frameUID: 'f' })).to.throw(RemoteNodeNotFoundError);
            expect(() => service.localPush(42 as any, frame)).to.throw(
                RemoteNodeNotFoundError,
                'A remote node uid must be a non-empty string, got number',
            );
        });

        it('what is not a frame, another event name, a malformed completed event or a bad pull count is a typed error', () => {
            expect(() => service.localPush('in', wire(DataSerializer.serialize(new DataObject('x'))))).to.throw(
                InvalidFrameError,
                'not a DataFrame',
            );
            expect(() => service.localPush('in', [])).to.throw(InvalidFrameError);
            expect(() => service.localPush('in', { __type: 'Nope' })).to.throw(Error, /Nope/);
            expect(() => service.localEvent('in', 'build')).to.throw(InvalidValueError, 'take the events completed and error, not build');
            expect(() => service.localEvent('in', 'completed', { frameUID: 1 })).to.throw(InvalidValueError, 'completed event');
            expect(() => service.localPull('in', { count: 0 })).to.throw(InvalidValueError, 'positive integer');
        });

        it('an answer for a service call nobody waits for is an InvalidValueError', () => {
            expect(() => service.settle('not-a-request')).to.throw(
                InvalidValueError,
                'no service call is waiting for the answer not-a-request',
            );
        });

        it('a push from the other model to a uid this model does not have fails that push', async () => {
            const client = await build(
                ModelBuilder.create()
                    .addService(new BusService(bus, 'client'))
                    .from()
                    .to(new RemoteSinkNode({ uid: 'ghost', service: BusService })) as ModelBuilder,
            );
            const error = new Promise<any>((resolve) => client.once('error', resolve));
            client.push(new DataFrame()).catch(() => undefined);
            const e = await error;
            expect(e.name).to.equal('NodeError');
            expect(e.cause).to.be.instanceOf(RemoteNodeNotFoundError);
        });
    });

    it('a remote node in a model without its remote service fails the build, naming the service', async () => {
        const e = await ModelBuilder.create()
            .from()
            .via(new RemoteNode({ uid: 'x', service: BusService }))
            .to()
            .build()
            .then(
                () => undefined,
                (x) => x,
            );
        expect(e).to.be.instanceOf(GraphValidationError);
        expect(e.message).to.equal('Node "x" failed to build: Remote node "x" needs a BusService in its model (addService)');
    });

    it('a RemoteServiceProxy without the service it forwards before it is an InvalidValueError', () => {
        expect(() => ModelBuilder.create().addService(new RemoteServiceProxy({ uid: 'settings' }))).to.throw(
            InvalidValueError,
            'A RemoteServiceProxy follows the service it forwards',
        );
    });
});
