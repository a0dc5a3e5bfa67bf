import { expect } from 'chai';
import {
    Absolute2DPosition,
    Absolute3DPosition,
    AngleUnit,
    DataFrame,
    DataObject,
    Fingerprint,
    FingerprintService,
    FingerprintingNode,
    GeographicalPosition,
    LinearVelocity,
    MemoryDataService,
    ModelBuilder,
    Orientation,
    RelativeRSSI,
    ServiceNotFoundError,
} from '../../src';
import { harness } from './helpers';

/** A node that lists the causes it warned about. */
class ProbeNode extends FingerprintingNode {
    public causes(): string[] {
        return Array.from(this.warned).sort();
    }
}

function query(rssi: Record<string, number>): DataFrame {
    const phone = new DataObject('phone');
    for (const [beacon, value] of Object.entries(rssi)) phone.addRelativePosition(new RelativeRSSI(beacon, value));
    return new DataFrame(phone);
}

async function serviceWith(
    ...fingerprints: [string, AbsolutePositionLike | undefined, Record<string, number>][]
): Promise<FingerprintService> {
    const service = new FingerprintService();
    for (const [uid, position, features] of fingerprints) await service.insert(uid, new Fingerprint(position, uid).addSample(features));
    return service;
}
type AbsolutePositionLike = Absolute2DPosition | Absolute3DPosition | GeographicalPosition;

describe('FingerprintingNode and FingerprintService options, exactly', () => {
    describe('which service', () => {
        it('a service given as an instance or by name is used, not the first in the model', async () => {
            const first = await serviceWith(['f', new Absolute2DPosition(1, 1), { a: -60 }]);
            const second = await serviceWith(['s', new Absolute2DPosition(7, 7), { a: -60 }]);
            second.name = 'survey';
            for (const service of [second, 'survey', second.uid]) {
                const { push } = await harness(new FingerprintingNode({ service, k: 1 }), [first, second]);
                const p = (await push(query({ a: -60 })))!.source!.getPosition() as Absolute2DPosition;
                expect([p.x, p.y]).to.deep.equal([7, 7]);
            }
            const { push } = await harness(new FingerprintingNode({ k: 1 }), [first, second]);
            const p = (await push(query({ a: -60 })))!.source!.getPosition() as Absolute2DPosition;
            expect([p.x, p.y]).to.deep.equal([1, 1]);
        });

        it('a name of a service that is not a FingerprintService fails the build', async () => {
            const other = new MemoryDataService(DataObject);
            other.name = 'objects';
            await expect(
                ModelBuilder.create()
                    .addService(other)
                    .from()
                    .via(new FingerprintingNode({ service: 'objects' }))
                    .to()
                    .build(),
            ).to.be.rejectedWith(/needs a FingerprintService/);
        });
    });

    it('features: a custom extractor replaces the RSSI values', async () => {
        const service = await serviceWith(['x', new Absolute2DPosition(3, 4), { wifi: 12 }]);
        const { push } = await harness(new FingerprintingNode({ k: 1, features: () => new Map([['wifi', 12]]) }), [service]);
        const p = (await push(new DataFrame(new DataObject('phone'))))!.source!.getPosition() as Absolute2DPosition;
        expect([p.x, p.y]).to.deep.equal([3, 4]);
    });

    it('a NaN RSSI is not a feature', async () => {
        // with b = NaN in the query every distance would be NaN
        const service = await serviceWith(['x', new Absolute2DPosition(3, 4), { a: -60 }]);
        const { push } = await harness(new FingerprintingNode({ k: 1 }), [service]);
        const p = (await push(query({ a: -60, b: NaN })))!.source!.getPosition() as Absolute2DPosition;
        expect([p.x, p.y]).to.deep.equal([3, 4]);
    });

    it('missingValue: the fill of features heard on one side only (default -100 dBm)', async () => {
        // query a = -60; p1 has a = -60 and b = -95, p2 a = -50 (manhattan):
        // fill -100: p1 |-100 + 95| = 5 against p2 10: p1; fill -65: p1 30 against p2 10: p2
        const service = await serviceWith(
            ['p1', new Absolute2DPosition(0, 0), { a: -60, b: -95 }],
            ['p2', new Absolute2DPosition(10, 0), { a: -50 }],
        );
        const at = async (missingValue?: number) => {
            const { push } = await harness(new FingerprintingNode({ k: 1, distance: 'manhattan', missingValue }), [service]);
            return ((await push(query({ a: -60 })))!.source!.getPosition() as Absolute2DPosition).x;
        };
        expect(await at()).to.equal(0);
        expect(await at(-65)).to.equal(10);
    });

    it('fingerprintFilter leaves fingerprints out (here the nearest)', async () => {
        const service = await serviceWith(
            ['p1', new Absolute2DPosition(0, 0), { a: -60 }],
            ['p2', new Absolute2DPosition(10, 0), { a: -70 }],
        );
        const { push } = await harness(new FingerprintingNode({ k: 1, fingerprintFilter: (fp) => fp.uid !== 'p1' }), [service]);
        const p = (await push(query({ a: -60 })))!.source!.getPosition() as Absolute2DPosition;
        expect(p.x).to.equal(10);
    });

    it('a fingerprint without a position is not a neighbour (the k nearest are those with one)', async () => {
        const service = await serviceWith(['nowhere', undefined, { a: -60 }], ['p2', new Absolute2DPosition(10, 0), { a: -70 }]);
        const { push } = await harness(new FingerprintingNode({ k: 2 }), [service]);
        const p = (await push(query({ a: -60 })))!.source!.getPosition() as Absolute2DPosition;
        expect(p.x).to.equal(10);
    });

    it('with k = 1 a nearer fingerprint without a position does not hide the nearest one with a position', async () => {
        // 'nowhere' matches the query exactly (distance 0), p2 is 10 dB off: the one neighbour is p2
        const service = await serviceWith(['nowhere', undefined, { a: -60 }], ['p2', new Absolute2DPosition(10, 0), { a: -70 }]);
        const node = new ProbeNode({ k: 1 });
        const { push, warnings } = await harness(node, [service]);
        const p = (await push(query({ a: -60 })))!.source!.getPosition() as Absolute2DPosition | undefined;
        expect(warnings).to.deep.equal([]);
        expect([p!.x, p!.y]).to.deep.equal([10, 0]);
    });

    it('a database of fingerprints none of which has a position is not called empty', async () => {
        const service = await serviceWith(['nowhere', undefined, { a: -60 }], ['elsewhere', undefined, { a: -70 }]);
        const node = new ProbeNode({ k: 1 });
        const { push, warnings } = await harness(node, [service]);
        expect((await push(query({ a: -60 })))!.source!.getPosition()).to.equal(undefined);
        expect(node.causes()).to.deep.equal(['no-candidate']);
        expect(warnings).to.have.length(1);
        expect(warnings[0]).to.match(
            /: none of the 2 fingerprints in the database can be a neighbour \(one needs a position and a feature distance that is a number\): frame passed on unchanged$/,
        );
        const filtered = new ProbeNode({ fingerprintFilter: () => false });
        const second = await harness(filtered, [await serviceWith(['p1', new Absolute2DPosition(0, 0), { a: -60 }])]);
        await second.push(query({ a: -60 }));
        expect(second.warnings).to.have.length(1);
        expect(second.warnings[0]).to.match(
            /: none of the 1 fingerprints in the database can be a neighbour \(one needs a position, to pass fingerprintFilter and a feature distance that is a number\): frame passed on unchanged$/,
        );
    });

    it('2D fingerprints give an Absolute2DPosition; 3D ones the mean height and a spread that counts it', async () => {
        const flat = await serviceWith(['p1', new Absolute2DPosition(0, 0), { a: -60 }], ['p2', new Absolute2DPosition(2, 0), { a: -62 }]);
        const two = await harness(new FingerprintingNode({ k: 2, weighted: false }), [flat]);
        const p = (await two.push(query({ a: -61 })))!.source!.getPosition()!;
        expect(p).to.be.instanceOf(Absolute2DPosition);
        expect(p.accuracy.valueOf()).to.equal(1); // each 1 m from the mean (1, 0)
        const space = await serviceWith(
            ['p1', new Absolute3DPosition(0, 0, 0), { a: -60 }],
            ['p2', new Absolute3DPosition(2, 0, 4), { a: -62 }],
        );
        const three = await harness(new FingerprintingNode({ k: 2, weighted: false }), [space]);
        const q = (await three.push(query({ a: -61 })))!.source!.getPosition() as Absolute3DPosition;
        expect(q).to.be.instanceOf(Absolute3DPosition);
        expect([q.x, q.y, q.z]).to.deep.equal([1, 0, 2]);
        // each sqrt(1 + 4) from the mean
        expect(q.accuracy.valueOf()).to.be.closeTo(Math.sqrt(5), 1e-12);
    });

    it('an exact match leaves the accuracy at its default; the previous orientation and velocity are kept', async () => {
        const service = await serviceWith(
            ['p1', new Absolute2DPosition(0, 0), { a: -60 }],
            ['p2', new Absolute2DPosition(10, 0), { a: -70 }],
        );
        const { push } = await harness(new FingerprintingNode({ k: 2 }), [service]);
        const frame = query({ a: -60 });
        const previous = new Absolute2DPosition(5, 5);
        previous.orientation = Orientation.fromEuler({ yaw: 90, pitch: 0, roll: 0, unit: AngleUnit.DEGREE });
        previous.velocity.linear = new LinearVelocity(1, 0, 0);
        frame.source!.setPosition(previous);
        const p = (await push(frame))!.source!.getPosition() as Absolute2DPosition;
        expect([p.x, p.y]).to.deep.equal([0, 0]);
        expect(p.accuracy.valueOf()).to.equal(1);
        expect(p.orientation!.toYawPitchRoll(AngleUnit.DEGREE).yaw).to.be.closeTo(90, 1e-9);
        expect(p.velocity.linear.toArray()).to.deep.equal([1, 0, 0]);
        // a previous position without an orientation
        const bare = query({ a: -60 });
        bare.source!.setPosition(new Absolute2DPosition(5, 5));
        const q = (await push(bare))!.source!.getPosition()!;
        expect(q.orientation).to.equal(undefined);
    });

    it('warnings: no features, no position offline, an empty database, mixed kinds of neighbours', async () => {
        const mixed = await serviceWith(
            ['p1', new Absolute2DPosition(0, 0), { a: -60 }],
            ['g', new GeographicalPosition(50, 4), { a: -61 }],
        );
        const node = new ProbeNode({ k: 2 });
        const { push, warnings } = await harness(node, [mixed]);
        expect((await push(query({ a: -60 })))!.source!.getPosition()).to.equal(undefined);
        await push(new DataFrame(new DataObject('phone')));
        expect(warnings[0]).to.contain('the nearest fingerprints mix geographical and cartesian positions: frame passed on unchanged');
        expect(node.causes()).to.deep.equal(['mixed-references', 'no-features']);
        const offline = new ProbeNode({ mode: 'offline' });
        await (await harness(offline, [new FingerprintService()])).push(query({ a: -60 }));
        expect(offline.causes()).to.deep.equal(['no-position']);
        const empty = new ProbeNode();
        await (await harness(empty, [new FingerprintService()])).push(query({ a: -60 }));
        expect(empty.causes()).to.deep.equal(['empty-database']);
    });

    it('processObject without a service (the node never built into a model) throws a ServiceNotFoundError', async () => {
        const node = new FingerprintingNode();
        const frame = query({ a: -60 });
        await expect(node.processObject(frame.source!, frame)).to.be.rejectedWith(ServiceNotFoundError, 'has no FingerprintService');
    });

    describe('FingerprintService', () => {
        it('findNearest: a custom distance gets its own copies of the aligned vectors (query keys first, then the fingerprint-only ones)', async () => {
            const service = await serviceWith(
                ['p1', new Absolute2DPosition(0, 0), { a: -50, b: -60 }],
                ['p2', new Absolute2DPosition(1, 0), { c: -70, d: -80 }],
            );
            const seen: [number[], number[]][] = [];
            const out = await service.findNearest(new Map([['a', -55]]), {
                k: 2,
                distance: (a, b) => {
                    seen.push([a, b]);
                    return a.length;
                },
            });
            expect(seen).to.deep.equal([
                [
                    [-55, -100],
                    [-50, -60],
                ],
                [
                    [-55, -100, -100],
                    [-100, -70, -80],
                ],
            ]);
            expect(out.map((n) => [n.fingerprint.uid, n.distance])).to.deep.equal([
                ['p1', 2],
                ['p2', 3],
            ]);
        });

        it('findNearest: NaN distances are left out; k larger than the database gives them all; k below 1 gives one', async () => {
            const service = await serviceWith(
                ['p1', new Absolute2DPosition(0, 0), { a: -50 }],
                ['p2', new Absolute2DPosition(1, 0), { a: -70 }],
            );
            const nan = await service.findNearest(new Map([['a', -55]]), { k: 5, distance: (_a, b) => (b[0] === -50 ? NaN : 1) });
            expect(nan.map((n) => n.fingerprint.uid)).to.deep.equal(['p2']);
            const all = await service.findNearest(new Map([['a', -55]]), { k: 5 });
            expect(all.map((n) => [n.fingerprint.uid, n.distance])).to.deep.equal([
                ['p1', 5],
                ['p2', 15],
            ]);
            expect(await service.findNearest(new Map([['a', -55]]), { k: 0 })).to.have.length(1);
            expect(await service.findNearest(new Map([['a', -55]]), { filter: (fp) => fp.uid === 'p2' })).to.have.length(1);
        });

        it('the index loads once; a model build reloads it (the store may have changed)', async () => {
            const driver = new MemoryDataService<string, Fingerprint>(Fingerprint);
            const service = new FingerprintService(driver);
            await driver.insert('p1', new Fingerprint(new Absolute2DPosition(0, 0), 'p1'));
            expect(await service.size()).to.equal(1);
            // a change behind the service's back is not seen...
            await driver.insert('p2', new Fingerprint(new Absolute2DPosition(1, 0), 'p2'));
            expect(await service.size()).to.equal(1);
            // ...until a model with the service is built
            await ModelBuilder.create().addService(service).from().to().build();
            expect(await service.size()).to.equal(2);
        });

        it('a failed load is retried on the next use', async () => {
            const driver = new MemoryDataService<string, Fingerprint>(Fingerprint);
            await driver.insert('p1', new Fingerprint(new Absolute2DPosition(0, 0), 'p1'));
            let failures = 1;
            const findAll = driver.findAll.bind(driver);
            driver.findAll = async (...args) => {
                if (failures-- > 0) throw new Error('store offline');
                return findAll(...args);
            };
            const service = new FingerprintService(driver);
            await expect(service.size()).to.be.rejectedWith('store offline');
            expect(await service.size()).to.equal(1);
        });
    });
});
