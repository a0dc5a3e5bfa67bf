import { expect } from 'chai';
import {
    DataObject,
    DataObjectService,
    MemoryDataService,
    NodeError,
    READ_SERVICE_METHODS,
    Service,
    ServiceCallForbiddenError,
    ServiceExposure,
    WRITE_SERVICE_METHODS,
    deserializeError,
    errorFields,
    publicServiceMethods,
    serializeError,
} from '../../src';

class Counter extends Service {
    public n = 0;
    public label = 'a string, not a method';
    /** an own function property */
    public bump = (k: number) => (this.n += k);
    /** an own function property with a private name */
    public _hidden = () => 'hidden';

    public increment(by = 1): number {
        this.n += by;
        return this.n;
    }

    public fail(): never {
        throw new Error('bad call');
    }

    public async failLater(): Promise<never> {
        throw new Error('bad later');
    }

    public get double(): number {
        return this.n * 2;
    }

    public _secret(): string {
        return 'secret';
    }
}

class LoudCounter extends Counter {
    public shout(): string {
        return 'HI';
    }

    public increment(by = 1): number {
        return super.increment(10 * by);
    }
}

const sorted = (xs: Iterable<string>) => Array.from(xs).sort();

async function rejection(p: Promise<unknown>): Promise<Error> {
    return p.then(
        () => expect.fail('resolved'),
        (e) => e,
    );
}

describe('publicServiceMethods', () => {
    it("lists the methods of the service's own classes and its own function properties, nothing private or inherited from Service", () => {
        expect(sorted(publicServiceMethods(new LoudCounter()))).to.deep.equal(['bump', 'fail', 'failLater', 'increment', 'shout']);
        expect(sorted(publicServiceMethods(new Counter()))).to.deep.equal(['bump', 'fail', 'failLater', 'increment']);
        class Bare extends Service {}
        expect(publicServiceMethods(new Bare())).to.deep.equal([]);
    });

    it('an object that is no Service gives its own functions, not those of Object.prototype', () => {
        const plain = { ping: () => 'pong', value: 1 };
        expect(publicServiceMethods(plain as any)).to.deep.equal(['ping']);
    });
});

describe('ServiceExposure: what may be called', () => {
    it('a DataService exposes its read methods, and its writes only with allowWrites', () => {
        const objects = new DataObjectService(new MemoryDataService(DataObject));
        expect(sorted(new ServiceExposure(objects).methods)).to.deep.equal(['count', 'findAll', 'findByUID', 'findOne']);
        expect(sorted(new ServiceExposure(objects, { allowWrites: true }).methods)).to.deep.equal(
            sorted(READ_SERVICE_METHODS.concat(WRITE_SERVICE_METHODS)),
        );
        expect(sorted(WRITE_SERVICE_METHODS)).to.deep.equal(['delete', 'deleteAll', 'insert']);
    });

    it('another service exposes the read names by default (which it lacks), all its public methods with allowWrites', () => {
        const counter = new LoudCounter();
        const readOnly = new ServiceExposure(counter);
        expect(sorted(readOnly.methods)).to.deep.equal(sorted(READ_SERVICE_METHODS));
        expect(readOnly.refusal('findAll')).to.equal('Method findAll of service LoudCounter cannot be called remotely');
        expect(readOnly.refusal('increment')).to.equal('Method increment of service LoudCounter cannot be called remotely');
        const writable = new ServiceExposure(counter, { allowWrites: true });
        expect(sorted(writable.methods)).to.deep.equal(['bump', 'fail', 'failLater', 'increment', 'shout']);
        expect(writable.refusal('increment')).to.equal(undefined);
    });

    it('a methods list replaces the defaults, without private names or those of EventEmitter and Service', () => {
        const counter = new Counter();
        const e = new ServiceExposure(counter, { methods: ['increment', 'emit', 'on', 'setUID', 'constructor', '_secret', 'label'] });
        expect(sorted(e.methods)).to.deep.equal(['increment', 'label']);
        // listed, but not a function of the service
        expect(e.refusal('label')).to.equal('Method label of service Counter cannot be called remotely');
        expect(e.refusal('emit')).to.equal('Method emit of service Counter cannot be called remotely');
    });

    it('names the caller and the service as given; a refused write says how to allow it', () => {
        const objects = new DataObjectService(new MemoryDataService(DataObject));
        const e = new ServiceExposure(objects, { caller: 'by a worker' }, 'objects');
        expect(e.name).to.equal('objects');
        expect(e.refusal('insert')).to.equal(
            'Method insert of service objects cannot be called by a worker (the service is exposed read-only: expose it with allowWrites)',
        );
        expect(e.refusal('drop')).to.equal('Method drop of service objects cannot be called by a worker');
        expect(e.refusal(42)).to.equal('Method 42 of service objects cannot be called by a worker');
        expect(e.refusal(undefined)).to.equal('Method undefined of service objects cannot be called by a worker');
        expect(new ServiceExposure(objects).name).to.equal('DataObjectService');
        // a write name that is listed but not a method of the service: refused without the read-only hint
        const counter = new ServiceExposure(new Counter(), { methods: ['insert'] });
        expect(counter.refusal('insert')).to.equal('Method insert of service Counter cannot be called remotely');
    });
});

describe('ServiceExposure: calls and events', () => {
    it('resolves with the result, passing the arguments', async () => {
        const counter = new LoudCounter();
        const e = new ServiceExposure(counter, { allowWrites: true });
        expect(await e.call('increment', [2])).to.equal(20);
        expect(await e.call('bump', [3])).to.equal(23);
        expect(counter.n).to.equal(23);
    });

    it('a refused call rejects with a ServiceCallForbiddenError and does not run', async () => {
        const counter = new Counter();
        const e = new ServiceExposure(counter);
        const err = await rejection(e.call('increment', [1]));
        expect(err).to.be.instanceOf(ServiceCallForbiddenError);
        expect(err.message).to.equal('Method increment of service Counter cannot be called remotely');
        expect(counter.n).to.equal(0);
    });

    it("a method's error, thrown or rejected, is the call's rejection", async () => {
        const e = new ServiceExposure(new Counter(), { allowWrites: true });
        let sync: Promise<unknown> | undefined;
        expect(() => (sync = e.call('fail', []))).to.not.throw();
        expect((await rejection(sync!)).message).to.equal('bad call');
        expect((await rejection(e.call('failLater', []))).message).to.equal('bad later');
    });

    it('on() listens to an event of the service and gives the function that stops it', () => {
        const counter = new Counter();
        const e = new ServiceExposure(counter);
        const seen: unknown[][] = [];
        const off = e.on('tick', (...args) => seen.push(args));
        counter.emit('tick', 1, 'a');
        off();
        counter.emit('tick', 2, 'b');
        expect(seen).to.deep.equal([[1, 'a']]);
        expect(counter.listenerCount('tick')).to.equal(0);
    });
});

describe('errors across a channel', () => {
    it('serializeError keeps name, message, stack and the uids of a NodeError; without details only name and message', () => {
        const e = new NodeError('node broke', 'node-1', 'frame-7');
        const full = serializeError(e);
        expect(full).to.deep.equal({ name: 'NodeError', message: 'node broke', stack: e.stack, nodeUID: 'node-1', frameUID: 'frame-7' });
        expect(serializeError(e, false)).to.deep.equal({ name: 'NodeError', message: 'node broke' });
        const plain = new TypeError('wrong type');
        expect(serializeError(plain)).to.deep.equal({ name: 'TypeError', message: 'wrong type', stack: plain.stack });
        const nameless = new Error('x');
        nameless.name = '';
        expect(serializeError(nameless, false)).to.deep.equal({ name: 'Error', message: 'x' });
        expect(serializeError('just text')).to.deep.equal({ name: 'Error', message: 'just text' });
        expect(serializeError(42, false)).to.deep.equal({ name: 'Error', message: '42' });
    });

    it('errorFields bounds the name to 100 and the message to 10000 characters, with placeholders for what is missing', () => {
        const f = errorFields({ name: 'N'.repeat(150), message: 'm'.repeat(20000) });
        expect(f.name).to.equal('N'.repeat(100));
        expect(f.message).to.equal('m'.repeat(10000));
        expect(errorFields({ name: 'RangeError', message: 'short' })).to.deep.equal({ name: 'RangeError', message: 'short' });
        expect(errorFields(undefined)).to.deep.equal({ name: 'Error', message: 'unknown remote error' });
        expect(errorFields({ name: 5 as any, message: {} as any })).to.deep.equal({ name: 'Error', message: 'unknown remote error' });
    });

    it('deserializeError rebuilds an Error with the name and a string stack', () => {
        const e = deserializeError({ name: 'NodeError', message: 'node broke', stack: 'NodeError: node broke\n    at remote' });
        expect(e).to.be.instanceOf(Error);
        expect([e.name, e.message, e.stack]).to.deep.equal(['NodeError', 'node broke', 'NodeError: node broke\n    at remote']);
        const noStack = deserializeError({ name: 'X', message: 'y', stack: 5 as any });
        expect(noStack.stack).to.be.a('string');
        expect(noStack.stack).to.not.equal(5);
        expect(deserializeError({} as any).message).to.equal('unknown remote error');
    });
});
