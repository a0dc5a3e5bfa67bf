import { expect } from 'chai';
import {
    Absolute2DPosition,
    CallbackSinkNode,
    DataFrame,
    DataObject,
    DataSerializer,
    ModelBuilder,
    TrajectoryEntry,
    TrajectoryService,
} from '../../src';

class Robot extends DataObject {}

function at(x: number, t: number): Absolute2DPosition {
    const p = new Absolute2DPosition(x, 2 * x);
    p.timestamp = t;
    return p;
}

describe('TrajectoryService', () => {
    it('returns the positions of one object oldest first, within an inclusive time range', async () => {
        const service = new TrajectoryService();
        // appended out of order, two objects
        for (const [uid, x, t] of [
            ['a', 3, 300],
            ['a', 1, 100],
            ['b', 9, 150],
            ['a', 2, 200],
            ['a', 4, 400],
        ] as const) {
            await service.append(uid, at(x, t));
        }
        const xs = (ps: Absolute2DPosition[]) => ps.map((p) => p.x);
        expect(xs((await service.findTrajectory('a')) as Absolute2DPosition[])).to.deep.equal([1, 2, 3, 4]);
        expect(xs((await service.findTrajectory('a', 200)) as Absolute2DPosition[])).to.deep.equal([2, 3, 4]);
        expect(xs((await service.findTrajectory('a', undefined, 300)) as Absolute2DPosition[])).to.deep.equal([1, 2, 3]);
        expect(xs((await service.findTrajectory('a', 200, 300)) as Absolute2DPosition[])).to.deep.equal([2, 3]);
        expect(xs((await service.findTrajectory('a', 201, 299)) as Absolute2DPosition[])).to.deep.equal([]);
        expect(xs((await service.findTrajectory('b')) as Absolute2DPosition[])).to.deep.equal([9]);
        expect(await service.findTrajectory('nobody')).to.deep.equal([]);
        const p = (await service.findTrajectory('a', 100, 100))[0] as Absolute2DPosition;
        expect(p).to.be.instanceOf(Absolute2DPosition);
        expect([p.x, p.y, p.timestamp]).to.deep.equal([1, 2, 100]);
    });

    it('keys an entry by object and timestamp: a second position at the same time replaces the first', async () => {
        const service = new TrajectoryService();
        const entry = await service.append('a', at(1, 100));
        expect(entry.uid).to.equal('a:100');
        expect(entry.objectUID).to.equal('a');
        expect(entry.timestamp).to.equal(100);
        await service.append('a', at(5, 100));
        expect(await service.count()).to.equal(1);
        expect(((await service.findTrajectory('a'))[0] as Absolute2DPosition).x).to.equal(5);
    });

    it('entries serialise with their position', () => {
        const entry = new TrajectoryEntry('obj', at(7, 70));
        const back = DataSerializer.deserialize(DataSerializer.serialize(entry)) as TrajectoryEntry;
        expect(back).to.be.instanceOf(TrajectoryEntry);
        expect([back.uid, back.objectUID, back.timestamp]).to.deep.equal(['obj:70', 'obj', 70]);
        expect((back.position as Absolute2DPosition).x).to.equal(7);
        const empty = new TrajectoryEntry();
        expect([empty.uid, empty.objectUID, empty.timestamp, empty.position]).to.deep.equal([':0', '', 0, undefined]);
    });

    it('the sinks append every stored position, none with autoBind false, only those of options.dataService objects', async () => {
        const run = async (service: TrajectoryService) => {
            const model = await ModelBuilder.create()
                .addService(service)
                .from()
                .to(new CallbackSinkNode(() => undefined))
                .build();
            for (const [uid, Type] of [
                ['robot', Robot],
                ['thing', DataObject],
            ] as const) {
                const object = new Type(uid);
                object.setPosition(at(1, 100));
                await model.push(new DataFrame(object)).completed();
            }
            await model.destroy();
            return (await service.findAll()).map((e) => e.uid).sort();
        };
        expect(await run(new TrajectoryService())).to.deep.equal(['robot:100', 'thing:100']);
        expect(await run(new TrajectoryService(undefined, { autoBind: false }))).to.deep.equal([]);
        expect(await run(new TrajectoryService(undefined, { dataService: Robot }))).to.deep.equal(['robot:100']);
        expect(new TrajectoryService().options).to.deep.equal({});
    });
});
