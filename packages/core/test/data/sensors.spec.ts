import { expect } from 'chai';
import {
    SensorValue,
    Acceleration,
    AngularVelocity,
    LinearVelocity,
    Magnetism,
    Temperature,
    Pressure,
    Humidity,
    Vector3,
    AccelerationUnit,
    AngularVelocityUnit,
    MagnetismUnit,
    PressureUnit,
    TemperatureUnit,
    UnitError,
    Magnetometer,
    Gyroscope,
    Accelerometer,
    AbsoluteOrientationSensor,
    RelativeOrientationSensor,
    OrientationSensor,
    GravitySensor,
    LinearAccelerationSensor,
    SensorObject,
    DataFrame,
    DataObject,
    DataSerializer,
    Orientation,
    AngleUnit,
    InvalidValueError,
} from '../../src';

describe('sensor values', () => {
    it('fromVector keeps the class and the components', () => {
        const a = Acceleration.fromVector(new Vector3(1, 2, 3));
        expect(a).to.be.instanceOf(Acceleration).and.instanceOf(SensorValue).and.instanceOf(Vector3);
        expect(a.toArray()).to.eql([1, 2, 3]);
        expect(Magnetism.fromVector({ x: 20, y: 0, z: -40 })).to.be.instanceOf(Magnetism);
    });

    it('each value names the unit it stores', () => {
        expect(new Acceleration().unit).to.equal(AccelerationUnit.METER_PER_SECOND_SQUARE);
        expect(new AngularVelocity().unit).to.equal(AngularVelocityUnit.RADIAN_PER_SECOND);
        expect(new Magnetism().unit).to.equal(MagnetismUnit.MICROTESLA);
        expect(new LinearVelocity().unit.name).to.equal('meter per second');
    });

    it('setting another unit is a typed error naming the conversion; the stored unit is accepted', () => {
        const w = new AngularVelocity(50, 20, 30);
        w.unit = AngularVelocityUnit.RADIAN_PER_SECOND;
        expect(() => (w.unit = AngularVelocityUnit.DEGREE_PER_MINUTE)).to.throw(UnitError, /AngularVelocity\.fromArray/);
        expect(w.toArray()).to.eql([50, 20, 30]);
    });

    it('Magnetism.fromArray converts: 0.2 G is 20 µT', () => {
        const b = Magnetism.fromArray([0.2, 0, -0.4], MagnetismUnit.GAUSS);
        expect(b.x).to.be.closeTo(20, 1e-9);
        expect(b.z).to.be.closeTo(-40, 1e-9);
    });

    it('scalar readings carry their unit and convert', () => {
        expect(new Temperature(21.5).to(TemperatureUnit.KELVIN).value).to.be.closeTo(294.65, 1e-9);
        expect(new Pressure(1013.25, PressureUnit.HECTOPASCAL).to(PressureUnit.PASCAL).value).to.be.closeTo(101325, 1e-6);
        const t = DataSerializer.deserialize<Temperature>(DataSerializer.serialize(new Temperature(30, TemperatureUnit.FAHRENHEIT)));
        expect(t).to.be.instanceOf(Temperature);
        expect(t.value).to.equal(30);
        expect(t.unit).to.equal(TemperatureUnit.FAHRENHEIT);
        expect(new Humidity(45).valueOf()).to.equal(45);
    });
});

describe('sensor objects', () => {
    it('start with a zero value of their class', () => {
        expect(new Magnetometer('m').value).to.be.instanceOf(Magnetism);
        expect(new Gyroscope('g').value!.toArray()).to.eql([0, 0, 0]);
        expect(new Accelerometer('a').value).to.be.instanceOf(Acceleration);
        expect(new GravitySensor('g').value).to.be.instanceOf(Acceleration);
        expect(new LinearAccelerationSensor('l').value).to.be.instanceOf(Acceleration);
        expect(new AbsoluteOrientationSensor('o').value).to.be.instanceOf(Orientation);
        expect(new RelativeOrientationSensor('o')).to.be.instanceOf(OrientationSensor);
    });

    it('a gyroscope round-trips with its value and frequency', () => {
        const g = new Gyroscope('g', new AngularVelocity(50, 20, 30), 100);
        const back = DataSerializer.deserialize<Gyroscope>(DataSerializer.serialize(g));
        expect(back).to.be.instanceOf(Gyroscope);
        expect(back.value).to.be.instanceOf(AngularVelocity);
        expect(back.value!.toArray()).to.eql([50, 20, 30]);
        expect(back.frequency).to.equal(100);
        const m = DataSerializer.deserialize<Magnetometer>(DataSerializer.serialize(new Magnetometer('m', new Magnetism(1, 2, 3))));
        expect(m.value).to.be.instanceOf(Magnetism);
        expect(m.value!.y).to.equal(2);
    });
});

describe('DataFrame sensors', () => {
    it('addSensor adds an object; getSensor finds the first of a class', () => {
        const frame = new DataFrame();
        const o = new AbsoluteOrientationSensor('phone', Orientation.fromEuler({ yaw: 90, unit: AngleUnit.DEGREE }), 50);
        frame.addObject(new DataObject('user'));
        frame.addSensor(o).addSensor(new Gyroscope('gyro'));
        expect(frame.getObjects()).to.have.length(3);
        expect(frame.getSensor(AbsoluteOrientationSensor)).to.equal(o);
        expect(frame.getSensor(OrientationSensor)).to.equal(o);
        expect(frame.getSensor(SensorObject)).to.equal(o);
        expect(frame.getSensor(Magnetometer)).to.equal(undefined);
    });

    it('addSensor of a non-sensor and addObject(undefined) are typed errors', () => {
        const frame = new DataFrame();
        expect(() => frame.addSensor(new DataObject('x') as any)).to.throw(InvalidValueError, /SensorObject/);
        expect(() => frame.addObject(undefined as any)).to.throw(InvalidValueError, /needs a DataObject, got undefined/);
        expect(frame.getObjects()).to.have.length(0);
    });

    it('Orientation.fromEuler takes upstream x/y/z components (XYZ order) and rejects mixing', () => {
        const q = Orientation.fromEuler({ x: 0, y: 0, z: 90, unit: AngleUnit.DEGREE });
        const v = new Vector3(1, 0, 0).applyQuaternion(q);
        expect(v.x).to.be.closeTo(0, 1e-12);
        expect(v.y).to.be.closeTo(1, 1e-12);
        expect(Orientation.fromEuler([0, 0, Math.PI / 2])).to.be.instanceOf(Orientation);
        expect(() => Orientation.fromEuler({ x: 1, yaw: 1 } as any)).to.throw(InvalidValueError, /not both/);
    });
});
