import { expect } from 'chai';
import {
    Absolute2DPosition,
    ActuatorObject,
    CANBERRA,
    CallbackNode,
    CallbackSinkNode,
    CallbackSourceNode,
    DataFrame,
    DataObject,
    DataSerializer,
    Edge,
    GraphBuilder,
    InvalidValueError,
    MemoryDataService,
    ModelBuilder,
    PlaceholderNode,
    Trajectory,
    TrajectoryEntry,
    TrajectoryService,
} from '../../src';

function objectAt(uid: string, x: number, t: number): DataObject {
    const object = new DataObject(uid);
    const p = new Absolute2DPosition(x, 0);
    p.timestamp = t;
    object.setPosition(p);
    return object;
}

const xs = (t: Trajectory | undefined) => t!.positions.map((p) => (p as Absolute2DPosition).x);

/** A subclass of upstream's document, as an application might keep. */
class Walk extends Trajectory {}

describe('upstream 1.x trajectories: queries, edges and the entries service', () => {
    it('an empty trajectory starts, ends and was created at -1', () => {
        const t = new Trajectory('a');
        expect([t.uid, t.trajectoryStart, t.trajectoryEnd, t.createdTimestamp, t.timestamps]).to.deep.equal(['a', -1, -1, -1, []]);
    });

    it('a driver made for a subclass of Trajectory is trajectory mode too, with instances of it', async () => {
        const service = new TrajectoryService(new MemoryDataService<string, any>(Walk));
        await service.appendPosition(objectAt('a', 1, 10));
        const all = await service.findAll();
        expect(all.map((t) => t.constructor)).to.deep.equal([Walk]);
        expect(xs(all[0])).to.deep.equal([1]);
    });

    it("an entry of an object's own trajectory carries no trajectory uid; appendPosition(undefined) is an InvalidValueError", async () => {
        const service = new TrajectoryService(new MemoryDataService<string, any>(Trajectory));
        const entry = await service.appendPosition(objectAt('a', 1, 10));
        expect([entry.uid, entry.trajectoryUID]).to.deep.equal(['a:10', undefined]);
        const e = await service.appendPosition(undefined as any).then(
            () => undefined,
            (x) => x,
        );
        expect(e).to.be.instanceOf(InvalidValueError);
        expect(e.message).to.equal('appendPosition: object "undefined" has no position');
    });

    it('findCurrentTrajectory: the one whose last position is latest, also when it began first', async () => {
        const service = new TrajectoryService(new MemoryDataService<string, any>(Trajectory));
        await service.appendPosition(objectAt('a', 1, 10), 'long');
        await service.appendPosition(objectAt('a', 2, 50), 'short');
        await service.appendPosition(objectAt('a', 3, 100), 'long');
        expect((await service.findCurrentTrajectory('a'))!.uid).to.equal('long');
        // a range bound is inclusive
        expect((await service.findTrajectoryByRange('a', 100, 100))!.uid).to.equal('long');
        expect((await service.findTrajectoryByRange('a', 50, 50))!.uid).to.equal('short');
    });

    it('queries on trajectory fields, sorts without a query, findOne by sort; delete and deleteAll by trajectory uid', async () => {
        const service = new TrajectoryService(new MemoryDataService<string, any>(Trajectory));
        await service.appendPosition(objectAt('a', 1, 10));
        await service.appendPosition(objectAt('a', 2, 20), 'a_walk');
        await service.appendPosition(objectAt('b', 3, 30));
        expect((await service.findAll({ uid: 'a_walk' })).map((t) => t.uid)).to.deep.equal(['a_walk']);
        expect((await service.findAll(undefined, { sort: [['uid', -1]] })).map((t) => t.uid)).to.deep.equal(['b', 'a_walk', 'a']);
        expect((await service.findOne({ objectUID: 'a' }, { sort: [['uid', -1]] }))!.uid).to.equal('a_walk');
        expect(await service.count({ uid: 'b' })).to.equal(1);
        const events: unknown[] = [];
        service.on('delete', (uid) => events.push(['delete', uid]));
        service.on('deleteAll', (query) => events.push(['deleteAll', query]));
        await service.delete('a'); // the object's own trajectory, not its walk
        expect((await service.findAll()).map((t) => t.uid).sort()).to.deep.equal(['a_walk', 'b']);
        await service.deleteAll({ uid: 'a_walk' });
        expect((await service.findAll()).map((t) => t.uid)).to.deep.equal(['b']);
        expect(events).to.deep.equal([
            ['delete', 'a'],
            ['deleteAll', { uid: 'a_walk' }],
        ]);
    });

    it('a service of entries keeps the core findOne, findByUID, count, delete and deleteAll', async () => {
        const service = new TrajectoryService();
        await service.appendPosition(objectAt('a', 1, 10));
        await service.appendPosition(objectAt('a', 2, 20));
        await service.appendPosition(objectAt('b', 3, 30));
        expect(await service.findOne({ objectUID: 'b' })).to.be.instanceOf(TrajectoryEntry);
        expect((await service.findByUID('a:20'))!.timestamp).to.equal(20);
        expect(await service.count({ objectUID: 'a' })).to.equal(2);
        await service.delete('a:10');
        expect(await service.count()).to.equal(2);
        await service.deleteAll({ objectUID: 'a' });
        expect((await service.findAll()).map((e) => e.uid)).to.deep.equal(['b:30']);
    });

    describe('graph, distance and actuator edges', () => {
        it('addEdge needs nodes at both ends', () => {
            const a = new PlaceholderNode('a');
            for (const edge of [new Edge(a, 'b' as any), new Edge('a' as any, a)]) {
                expect(() => GraphBuilder.create().addEdge(edge)).to.throw(InvalidValueError, 'addEdge needs an Edge between two nodes');
            }
        });

        it('a shape in via() gets only what the node before it passes on', async () => {
            const seen: string[] = [];
            const out: DataFrame[] = [];
            const model = await ModelBuilder.create()
                .from()
                .via(new CallbackNode(() => null)) // drops every frame
                .via(
                    GraphBuilder.create()
                        .from()
                        .via(new CallbackNode((f: DataFrame) => void seen.push(f.uid)))
                        .to(),
                )
                .to(new CallbackSinkNode((f: DataFrame) => void out.push(f)))
                .build();
            await model.push(new DataFrame());
            await model.whenIdle();
            expect([seen, out]).to.deep.equal([[], []]);
            await model.destroy();
        });

        it('findCurrentTrajectory: of two that end at the same time, the one that began first', async () => {
            const service = new TrajectoryService(new MemoryDataService<string, any>(Trajectory));
            await service.appendPosition(objectAt('a', 1, 10), 'first');
            await service.appendPosition(objectAt('a', 2, 20), 'second');
            await service.appendPosition(objectAt('a', 3, 30), 'first');
            await service.appendPosition(objectAt('a', 4, 30), 'second');
            expect((await service.findCurrentTrajectory('a'))!.uid).to.equal('first');
        });

        it('builder.graph.pull builds the shape and pulls it', async () => {
            const pulled: string[] = [];
            const builder = GraphBuilder.create()
                .from(
                    new CallbackSourceNode(() => {
                        pulled.push('pulled');
                        return undefined;
                    }),
                )
                .to();
            await builder.graph.pull();
            expect(pulled).to.deep.equal(['pulled']);
            await (await builder.graph.model()).destroy();
        });

        it('a failed builder.graph build that rejects with no reason is logged as such', async () => {
            const logged: string[] = [];
            const node = new PlaceholderNode('p');
            node.once('build', () => Promise.reject(undefined));
            const builder = ModelBuilder.create()
                .withLogger((level, message) => void logged.push(`${level}:${message}`))
                .from()
                .via(node)
                .to();
            await builder.graph.push(new DataFrame()).catch(() => undefined);
            expect(logged).to.deep.equal(['error:builder.graph failed to build: undefined']);
        });

        it('CANBERRA names itself in its errors', () => {
            expect(() => CANBERRA([1], [1, 2])).to.throw(InvalidValueError, 'CANBERRA: the points have 1 and 2 coordinates');
        });

        it('actuators: names are strings, propertyNames is a copy, a read object removes a property, errors list every name', async () => {
            const lamp = new ActuatorObject('lamp').addProperty('switch', () => 1).addProperty('dim', () => 2);
            expect(() => lamp.addProperty(42 as any, () => 1)).to.throw(InvalidValueError, 'a property name must be a non-empty string');
            lamp.propertyNames.push('hack');
            expect(lamp.propertyNames).to.deep.equal(['switch', 'dim']);
            const e = await lamp.invoke('nope').then(
                () => undefined,
                (x) => x,
            );
            expect(e.message).to.equal('Actuator "lamp" has no property "nope" (its properties: "switch", "dim")');
            const back = DataSerializer.deserialize<ActuatorObject>(DataSerializer.serialize(lamp));
            expect(back.removeProperty('dim')).to.equal(true);
            expect(back.propertyNames).to.deep.equal(['switch']);
        });
    });
});
