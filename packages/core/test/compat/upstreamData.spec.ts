import { expect } from 'chai';
import {
    Absolute2DPosition,
    Absolute3DPosition,
    Accuracy1D,
    Accuracy2D,
    AngleUnit,
    AngularVelocity,
    AngularVelocityUnit,
    AxisAngle,
    DataFrame,
    DataObject,
    DataObjectService,
    DataSerializer,
    DeserializationError,
    GeographicalPosition,
    InvalidValueError,
    LengthUnit,
    LinearVelocity,
    LinearVelocityUnit,
    MemoryDataService,
    Quaternion,
    ReferenceSpace,
    RelativeDistance,
    SensorObject,
    ServiceProxy,
    TemperatureUnit,
    TimeService,
    Unit,
    UnitValue,
} from '../../src';

// Upstream OpenHPS 1.x behaviour of data, serialisation, positions, math and units (issue #21).
describe('compat: upstream data, serialisation, positions, math and units', () => {
    describe('units', () => {
        it("upstream's own temperature declarations (celcius as the base) are the registered scales", () => {
            const celcius = new Unit('celcius', { baseName: 'temperature' });
            const fahrenheit = new Unit('fahrenheit', {
                baseName: 'temperature',
                definitions: [{ unit: 'celcius', offset: -32, magnitude: 5 / 9 }],
            });
            const kelvin = new Unit('kelvin', { baseName: 'temperature', definitions: [{ unit: 'celcius', offset: -273.15 }] });
            const rankine = new Unit('rankine', { baseName: 'temperature', definitions: [{ unit: 'kelvin', magnitude: 1 / 1.8 }] });
            expect(celcius).to.equal(TemperatureUnit.CELSIUS);
            expect(fahrenheit).to.equal(TemperatureUnit.FAHRENHEIT);
            expect(kelvin).to.equal(TemperatureUnit.KELVIN);
            expect(rankine).to.equal(TemperatureUnit.RANKINE);
            // a conflicting one still throws
            expect(
                () =>
                    new Unit('fahrenheit', { baseName: 'temperature', definitions: [{ unit: 'celcius', offset: -30, magnitude: 5 / 9 }] }),
            ).to.throw(/Conflicting definition of unit 'fahrenheit'/);
        });

        it('an offset scale defined on the other converts through its definition: 99 °F is 37.22222222222222 °C', () => {
            expect(TemperatureUnit.FAHRENHEIT.convert(99, TemperatureUnit.CELSIUS)).to.equal(37.22222222222222);
            expect(TemperatureUnit.CELSIUS.convert(100, TemperatureUnit.FAHRENHEIT)).to.equal(212);
            expect(TemperatureUnit.CELSIUS.convert(0, TemperatureUnit.KELVIN)).to.equal(273.15);
            expect(TemperatureUnit.KELVIN.convert(0, TemperatureUnit.CELSIUS)).to.equal(-273.15);
            // not defined on each other: through the base (kelvin)
            expect(TemperatureUnit.RANKINE.convert(491.67, TemperatureUnit.FAHRENHEIT)).to.be.closeTo(32, 1e-12);
        });

        it("a unit alone is written { name, __type: 'Unit' } and read back as the registered unit", () => {
            expect(DataSerializer.serialize(LengthUnit.CENTIMETER)).to.deep.equal({ name: 'centimeter', __type: 'Unit' });
            expect(DataSerializer.deserialize({ name: 'centimeter', __type: 'Unit' })).to.equal(LengthUnit.CENTIMETER);
            expect(DataSerializer.deserialize({ name: 'degree', __type: 'AngleUnit' })).to.equal(AngleUnit.DEGREE); // upstream's class name
            expect(() => DataSerializer.deserialize({ name: 'no such unit', __type: 'Unit' })).to.throw(
                DeserializationError,
                /Unknown unit "no such unit"/,
            );
            // a member declared as a unit stays { name } (the paper's serialised data object)
            expect(DataSerializer.serialize(new Absolute2DPosition(1, 2, LengthUnit.CENTIMETER)).unit).to.deep.equal({
                name: 'centimeter',
            });
        });

        it('a UnitValue round-trips', () => {
            const json = DataSerializer.serialize(new UnitValue(5, LengthUnit.METER));
            expect(json).to.deep.equal({ value: 5, unit: { name: 'meter' }, __type: 'UnitValue' });
            const back = DataSerializer.deserialize<UnitValue>(json);
            expect(back).to.be.instanceOf(UnitValue);
            expect([back.value, back.unit]).to.deep.equal([5, LengthUnit.METER]);
        });
    });

    describe('serialisation', () => {
        it('undefined entries of an array member (in-memory documents) are absent', () => {
            const object = new DataObject('a');
            object.addRelativePosition(new RelativeDistance(new DataObject('b'), 2));
            object.addRelativePosition(new RelativeDistance(new DataObject('c'), 3));
            const json = DataSerializer.serialize(object);
            json.relativePositions = [undefined, json.relativePositions[1]];
            const back = DataSerializer.deserialize(json, DataObject);
            expect(back.getRelativePositions().map((r) => r.referenceObjectUID)).to.deep.equal(['c']);
        });

        it('a position without an accuracy deserialises without one', () => {
            const p = new Absolute2DPosition(1, 2, LengthUnit.CENTIMETER);
            const back = DataSerializer.deserialize<Absolute2DPosition>(DataSerializer.serialize(p));
            expect(back.hasAccuracy).to.equal(false);
            expect(back.accuracyUnit).to.equal(LengthUnit.CENTIMETER);
            const q = new Absolute2DPosition(1, 2).setAccuracy(new Accuracy1D(3, LengthUnit.CENTIMETER));
            const backQ = DataSerializer.deserialize<Absolute2DPosition>(DataSerializer.serialize(q));
            expect([backQ.accuracy.valueOf(), backQ.accuracyUnit]).to.deep.equal([3, LengthUnit.CENTIMETER]);
        });

        it('a sensor value carries an accuracy: (1, 2, 3) m/s with 1 x 1 cm/s round-trips', () => {
            const v = new LinearVelocity(1, 2, 3).setAccuracy(new Accuracy2D(1, 1, LinearVelocityUnit.CENTIMETER_PER_SECOND));
            const back = DataSerializer.deserialize<LinearVelocity>(DataSerializer.serialize(v));
            expect(back).to.be.instanceOf(LinearVelocity);
            expect([back.x, back.y, back.z]).to.deep.equal([1, 2, 3]);
            expect(back.accuracy).to.be.instanceOf(Accuracy2D);
            expect([(back.accuracy as Accuracy2D).x, back.accuracy!.unit]).to.deep.equal([1, LinearVelocityUnit.CENTIMETER_PER_SECOND]);
            expect(new LinearVelocity(1, 0, 0).accuracy).to.equal(undefined);
        });

        it("ServiceProxy without arguments is upstream's forwarding Proxy handler; a partial form is a typed error", () => {
            const time = new TimeService(() => 42);
            const proxied = new Proxy(time, new ServiceProxy() as ProxyHandler<TimeService>);
            expect(proxied.now()).to.equal(42);
            expect(proxied.uid).to.equal(time.uid);
            expect(() => new (ServiceProxy as any)({ call() {} })).to.throw(InvalidValueError, /descriptor/);
        });
    });

    describe('frames and objects', () => {
        it('new DataFrame(frame) copies uid, time, objects and source', () => {
            const phone = new DataObject('phone');
            const frame = new DataFrame(phone);
            frame.addObject(new DataObject('beacon'));
            frame.createdTimestamp = 1234;
            const copy = new DataFrame(frame);
            expect([copy.uid, copy.createdTimestamp, copy.source]).to.deep.equal([frame.uid, 1234, phone]);
            expect(copy.getObjects().map((o) => o.uid)).to.deep.equal(['phone', 'beacon']);
            copy.removeObject('beacon'); // its own object table
            expect(frame.objectCount).to.equal(2);
            const unstamped = new DataFrame();
            expect(new DataFrame(unstamped).createdTimestamp).to.equal(unstamped.createdTimestamp);
        });

        it('clone(type) copies a data object into another DataObject class', () => {
            const object = new DataObject('phone', 'Phone');
            object.setPosition(new Absolute2DPosition(2, 3));
            const sensor = object.clone(SensorObject);
            expect(sensor).to.be.instanceOf(SensorObject);
            expect([sensor.uid, sensor.displayName]).to.deep.equal(['phone', 'Phone']);
            expect((sensor.getPosition() as Absolute2DPosition).x).to.equal(2);
            expect(sensor.getPosition()).to.not.equal(object.getPosition()); // deep
            expect(() => object.clone(Date as any)).to.throw(InvalidValueError, /DataObject class/);
        });
    });

    describe('positions and spaces', () => {
        it('a geographical position has no x, y, z (they would make the query path position.x ambiguous for SQL)', () => {
            const p = new GeographicalPosition(50.82, 4.39, 12);
            expect([(p as any).x, (p as any).y, (p as any).z]).to.deep.equal([undefined, undefined, undefined]);
        });

        it('a space rotation as { x, y, z, unit } is Euler angles (XYZ, radians by default)', () => {
            const space = new ReferenceSpace().rotation({ x: 0, y: 0, z: 90, unit: AngleUnit.DEGREE });
            const p = space.transform(new Absolute3DPosition(1, 0, 0));
            expect([p.x, p.y, p.z].map((c) => +c.toFixed(12))).to.deep.equal([0, 1, 0]);
            const radians = new ReferenceSpace().rotation({ x: 0, y: 0, z: Math.PI / 2 });
            expect(radians.rotationQuaternion.angleTo(space.rotationQuaternion)).to.be.closeTo(0, 1e-12);
            expect(() => new ReferenceSpace().rotation({ x: 0, y: 0, z: 1, order: 'ABC' } as any)).to.throw(InvalidValueError);
        });

        it('perspective(left, right, bottom, top, near, far) is a frustum', () => {
            const space = new ReferenceSpace().perspective(-0.5, 0.5, -0.5, 0.5, 2, 10);
            // a point on the near plane at the frustum's right edge projects to x = 1 (normalised device coordinates)
            const p = space.transform(new Absolute3DPosition(0.5, 0, -2));
            expect(+p.x.toFixed(12)).to.equal(1);
            expect(+p.z.toFixed(12)).to.equal(-1);
            const back = space.transform(p, { inverse: true });
            expect([back.x, back.y, back.z].map((c) => +c.toFixed(9))).to.deep.equal([0.5, 0, -2]);
            expect(() => new ReferenceSpace().perspective(-1, 1, -1, 1, 0, 10)).to.throw(InvalidValueError, /near/);
            expect(() => new ReferenceSpace().perspective(1, 1, -1, 1, 1, 10)).to.throw(InvalidValueError, /frustum/);
        });

        it('update(service) reloads the parent chain: a stored change of the root moves (7, 7) to (10, 10)', async () => {
            const service = new DataObjectService(new MemoryDataService(ReferenceSpace));
            const root = await service.insertObject(new ReferenceSpace());
            const floor = await service.insertObject(new ReferenceSpace(root).translation(5, 5));
            const room = await service.insertObject(new ReferenceSpace(floor).translation(2, 2));
            expect(
                room
                    .transform(new Absolute3DPosition(0, 0, 0))
                    .toVector3()
                    .toArray(),
            ).to.deep.equal([7, 7, 0]);
            const stored = (await service.findByUID(root.uid)) as ReferenceSpace;
            await service.insertObject(stored.translation(3, 3));
            expect(await room.update(service)).to.equal(room);
            expect(
                room
                    .transform(new Absolute3DPosition(0, 0, 0))
                    .toVector3()
                    .toArray(),
            ).to.deep.equal([10, 10, 0]);
            const orphan = new ReferenceSpace();
            orphan.parentUID = 'missing';
            let error: unknown;
            await orphan.update(service).catch((e) => (error = e));
            expect(error).to.be.instanceOf(InvalidValueError);
            expect((error as Error).message).to.match(/missing/);
        });
    });

    describe('math', () => {
        it('an AxisAngle without an angle is a rotation vector, and toAxisAngle gives one back exactly', () => {
            const v = new AxisAngle(0, 1.6580628, 0.6981317);
            expect(v.angle).to.equal(undefined);
            expect(v.length()).to.equal(Math.sqrt(1.6580628 ** 2 + 0.6981317 ** 2)); // the angle
            const q = Quaternion.fromAxisAngle(v);
            expect(q.angleTo(Quaternion.fromAxisAngle([0, 1.6580628, 0.6981317]))).to.equal(0);
            expect(DataSerializer.serialize(q.toAxisAngle())).to.deep.equal({ x: 0, y: 1.6580628, z: 0.6981317, __type: 'AxisAngle' });
            const back = DataSerializer.deserialize<AxisAngle>({ x: 0, y: 0, z: 2, __type: 'AxisAngle' });
            expect(back.angle).to.equal(undefined);
            expect(back.toQuaternion().angleTo(new Quaternion().setFromAxisAngle({ x: 0, y: 0, z: 1 } as any, 2))).to.be.closeTo(0, 1e-12);
            expect([new AxisAngle().x, new AxisAngle().angle]).to.deep.equal([1, 0]); // no rotation
        });
    });

    it('AngularVelocity keeps its stored unit (rad/s, the paper: velocities have a fixed unit)', () => {
        const value = new AngularVelocity(50, 20, 30);
        expect(() => (value.unit = AngularVelocityUnit.DEGREE_PER_MINUTE)).to.throw(/stores its components in radian per second/);
        expect([value.x, value.unit]).to.deep.equal([50, AngularVelocityUnit.RADIAN_PER_SECOND]);
    });
});
