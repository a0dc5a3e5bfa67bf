import { expect } from 'chai';
import {
    Absolute2DPosition,
    CallbackSinkNode,
    DataFrame,
    DataObject,
    DataSerializer,
    InvalidValueError,
    MemoryDataService,
    ModelBuilder,
    Trajectory,
    TrajectoryEntry,
    TrajectoryService,
} from '../../src';

function objectAt(uid: string, x: number, t: number): DataObject {
    const object = new DataObject(uid);
    const p = new Absolute2DPosition(x, 10 * x);
    p.timestamp = t;
    object.setPosition(p);
    return object;
}

const xs = (t: Trajectory | undefined) => t!.positions.map((p) => (p as Absolute2DPosition).x);

describe('upstream 1.x trajectories (issue 21)', () => {
    it('appendPosition stores one entry per position; findAll assembles the trajectories', async () => {
        const driver = new MemoryDataService<string, any>(Trajectory);
        const service = new TrajectoryService(driver);
        // out of order, two objects, one custom trajectory uid
        for (const [uid, x, t] of [
            ['a', 3, 30],
            ['a', 1, 10],
            ['b', 9, 15],
            ['a', 2, 20],
        ] as const) {
            await service.appendPosition(objectAt(uid, x, t));
        }
        const entry = await service.appendPosition(objectAt('a', 7, 70), 'a_walk');
        expect(entry).to.be.instanceOf(TrajectoryEntry);
        expect([entry.uid, entry.objectUID, entry.trajectoryUID, entry.timestamp]).to.deep.equal(['a_walk:70', 'a', 'a_walk', 70]);
        // the driver keeps the entries
        expect(await driver.count()).to.equal(5);
        expect(await driver.findByUID('a:10')).to.be.instanceOf(TrajectoryEntry);

        const all = await service.findAll();
        expect(all.map((t) => t.uid).sort()).to.deep.equal(['a', 'a_walk', 'b']);
        const a = all.find((t) => t.uid === 'a')!;
        expect(a).to.be.instanceOf(Trajectory);
        expect(a.objectUID).to.equal('a');
        expect(xs(a)).to.deep.equal([1, 2, 3]);
        expect(a.timestamps).to.deep.equal([10, 20, 30]);
        expect([a.trajectoryStart, a.trajectoryEnd, a.createdTimestamp]).to.deep.equal([10, 30, 10]);
        expect(await service.count()).to.equal(3);
        expect(await service.count({ objectUID: 'a' })).to.equal(2);
        expect((await service.findOne({ objectUID: 'b' }))!.uid).to.equal('b');
        expect((await service.findAll({ objectUID: 'a' }, { sort: [['uid', -1]] })).map((t) => t.uid)).to.deep.equal(['a_walk', 'a']);
        expect(xs(await service.findByUID('a_walk'))).to.deep.equal([7]);
        expect(await service.findByUID('nobody')).to.equal(undefined);
        expect((await service.findTrajectories('a')).sort()).to.deep.equal(['a', 'a_walk']);
        // the core per-position query still reads every position of the object
        expect((await service.findTrajectory('a')).map((p) => (p as Absolute2DPosition).x)).to.deep.equal([1, 2, 3, 7]);
    });

    it('findCurrentTrajectory is the one with the latest position; findTrajectoryByRange the latest one with a position in range, whole', async () => {
        const service = new TrajectoryService(new MemoryDataService<string, any>(Trajectory));
        await service.appendPosition(objectAt('a', 1, 10));
        await service.appendPosition(objectAt('a', 2, 20));
        await service.appendPosition(objectAt('a', 5, 50), 'later');
        await service.appendPosition(objectAt('a', 6, 60), 'later');
        expect((await service.findCurrentTrajectory('a'))!.uid).to.equal('later');
        expect((await service.findCurrentTrajectory(new DataObject('a')))!.uid).to.equal('later');
        expect(await service.findCurrentTrajectory('nobody')).to.equal(undefined);
        expect(xs(await service.findTrajectoryByRange('a', 15, 25))).to.deep.equal([1, 2]);
        expect(xs(await service.findTrajectoryByRange('a', 15))).to.deep.equal([5, 6]);
        expect(xs(await service.findTrajectoryByRange('a', undefined, 10))).to.deep.equal([1, 2]);
        expect(xs(await service.findTrajectoryByRange('a', new Date(55), new Date(65)))).to.deep.equal([5, 6]);
        expect(await service.findTrajectoryByRange('a', 21, 49)).to.equal(undefined);
    });

    it('insert replaces a whole trajectory, delete and deleteAll remove its entries', async () => {
        const driver = new MemoryDataService<string, any>(Trajectory);
        const service = new TrajectoryService(driver);
        await service.appendPosition(objectAt('a', 1, 10));
        await service.appendPosition(objectAt('a', 2, 20));
        await service.appendPosition(objectAt('b', 3, 30));
        const replacement = new Trajectory('a');
        replacement.positions = [objectAt('a', 8, 80).position!, objectAt('a', 9, 90).position!];
        const inserted: string[] = [];
        service.on('insert', (uid: string) => inserted.push(uid));
        expect(await service.insert('a', replacement)).to.equal(replacement);
        expect(inserted).to.deep.equal(['a']);
        expect(xs(await service.findByUID('a'))).to.deep.equal([8, 9]);
        expect(await driver.count()).to.equal(3);
        await service.delete('a');
        expect(await service.findByUID('a')).to.equal(undefined);
        expect(await driver.count()).to.equal(1);
        await service.appendPosition(objectAt('c', 4, 40));
        await service.deleteAll({ objectUID: 'b' });
        expect((await service.findAll()).map((t) => t.uid)).to.deep.equal(['c']);
        await service.deleteAll();
        expect(await driver.count()).to.equal(0);
        await service.insert('x', 42 as any).then(
            () => expect.fail('inserted'),
            (e) => {
                expect(e).to.be.instanceOf(InvalidValueError);
                expect(e.message).to.equal('TrajectoryService.insert("x"): a Trajectory or a TrajectoryEntry, not 42');
            },
        );
    });

    it('appendPosition of an object without a position rejects with an InvalidValueError naming it', async () => {
        const service = new TrajectoryService(new MemoryDataService<string, any>(Trajectory));
        const e = await service.appendPosition(new DataObject('nowhere')).then(
            () => undefined,
            (err) => err,
        );
        expect(e).to.be.instanceOf(InvalidValueError);
        expect(e.message).to.equal('appendPosition: object "nowhere" has no position');
    });

    it('options.defaultUID names the trajectory appendPosition(object) appends to', async () => {
        const service = new TrajectoryService(new MemoryDataService<string, any>(Trajectory), { defaultUID: (o) => `${o.uid}-track` });
        await service.appendPosition(objectAt('a', 1, 10));
        expect((await service.findAll()).map((t) => [t.uid, t.objectUID])).to.deep.equal([['a-track', 'a']]);
    });

    it('a service of entries keeps the core behaviour of the DataService methods', async () => {
        const service = new TrajectoryService();
        await service.appendPosition(objectAt('a', 1, 10));
        const all = await service.findAll();
        expect(all.map((e) => e.constructor)).to.deep.equal([TrajectoryEntry]);
        expect(all[0].uid).to.equal('a:10');
    });

    it('model.findDataService(Trajectory) is the service; the sinks append when autoBind is not false', async () => {
        for (const autoBind of [undefined, true, false]) {
            const service = new TrajectoryService(new MemoryDataService<string, any>(Trajectory), { autoBind });
            const model = await ModelBuilder.create()
                .addService(service)
                .from()
                .to(new CallbackSinkNode(() => undefined))
                .build();
            expect(model.findDataService(Trajectory)).to.equal(service);
            for (let t = 1; t <= 3; t++) await model.push(new DataFrame(objectAt('a', t, t))).completed();
            expect((await service.findAll()).map((tr) => tr.positions.length)).to.deep.equal(autoBind === false ? [] : [3]);
            await model.destroy();
        }
    });

    it('trajectories serialise with their positions', () => {
        const trajectory = new Trajectory('a', 'walk');
        trajectory.positions = [objectAt('a', 1, 10).position!];
        trajectory.createdTimestamp = 10;
        const back = DataSerializer.deserialize(DataSerializer.serialize(trajectory)) as Trajectory;
        expect(back).to.be.instanceOf(Trajectory);
        expect([back.uid, back.objectUID, back.createdTimestamp, back.trajectoryEnd]).to.deep.equal(['walk', 'a', 10, 10]);
        expect(back.positions[0]).to.be.instanceOf(Absolute2DPosition);
        const entry = new TrajectoryEntry('a', objectAt('a', 1, 10).position);
        entry.trajectoryUID = 'walk';
        expect((DataSerializer.deserialize(DataSerializer.serialize(entry)) as TrajectoryEntry).trajectoryUID).to.equal('walk');
    });
});
