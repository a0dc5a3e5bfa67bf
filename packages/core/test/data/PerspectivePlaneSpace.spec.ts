import { expect } from 'chai';
import {
    ReferenceSpace, PerspectivePlaneSpace, Absolute2DPosition, Accuracy1D, DataObject, AngleUnit, LengthUnit, Euler, DataSerializer,
    InvalidValueError,
} from '../../src';

/** The paper's video space (4 px per cm), nested in `parent`. */
const videoSpace = (parent?: ReferenceSpace) =>
    new ReferenceSpace(parent).translation(1040, 800).rotation(new Euler(180, 180, 0, 'ZXY', AngleUnit.DEGREE)).scale(4, 4);

/** Where a point at height h is seen on the floor: the ray from the camera centre c through it, down to z = 0. */
const floorImage = (c: { x: number; y: number; z: number }, p: { x: number; y: number }, h: number) => {
    const k = c.z / (c.z - h);
    return { x: c.x + (p.x - c.x) * k, y: c.y + (p.y - c.y) * k };
};

describe('PerspectivePlaneSpace', () => {
    const camera = { x: 130, y: -120, z: 200 };

    it('maps the floor-plane pixel of a point at a known height back to its true x, y (to 1e-9)', () => {
        const global = new ReferenceSpace(undefined, 'pps-global');
        const plane = new PerspectivePlaneSpace(global, { camera, height: 2.1 }).unit(LengthUnit.CENTIMETER);
        const video = videoSpace(plane);
        const floorOnly = videoSpace();
        for (const truth of [{ x: 5, y: 5 }, { x: 130, y: 100 }, { x: 255, y: 195 }, { x: 0, y: 200 }, { x: 260, y: 0 }]) {
            const f = floorImage(camera, truth, 2.1);
            // the pixel the warped image shows: the paper's floor mapping of the floor point
            const pixel = floorOnly.transform(new Absolute2DPosition(f.x, f.y, LengthUnit.CENTIMETER));
            const o = new DataObject();
            o.setPosition(pixel, video);
            const v = o.getPosition()!.toVector3(LengthUnit.CENTIMETER);
            expect(v.x, `x of ${JSON.stringify(truth)}`).to.be.closeTo(truth.x, 1e-9);
            expect(v.y, `y of ${JSON.stringify(truth)}`).to.be.closeTo(truth.y, 1e-9);
            // the floor mapping alone is off by (p - N) h / (H - h): 3.7 cm at the far corner (0, 200)
            o.setPosition(pixel, floorOnly);
            const w = o.getPosition()!.toVector3(LengthUnit.CENTIMETER);
            expect(w.x).to.be.closeTo(f.x, 1e-9);
            expect(w.y).to.be.closeTo(f.y, 1e-9);
            // toObjectPlane is the same mapping
            const q = plane.toObjectPlane(f.x, f.y);
            expect(q.x).to.be.closeTo(truth.x, 1e-9);
            expect(q.y).to.be.closeTo(truth.y, 1e-9);
        }
        // the far corner: the camera's ray misses the ball's centre by 2.1/197.9 of 320.5 cm
        const far = floorImage(camera, { x: 0, y: 200 }, 2.1);
        expect(Math.hypot(far.x - 0, far.y - 200)).to.be.closeTo((Math.hypot(130, 320) * 2.1) / 197.9, 1e-9);
    });

    it('scales positions and accuracies by 1 - h/H on the way back (a 1D accuracy by the mean over x, y and the unchanged z, as every space does)', () => {
        const plane = new PerspectivePlaneSpace(undefined, { camera, height: 20 }).unit(LengthUnit.CENTIMETER);
        const p = new Absolute2DPosition(40, 60, LengthUnit.CENTIMETER);
        p.accuracy = new Accuracy1D(10, LengthUnit.CENTIMETER);
        const back = plane.transform(p, { inverse: true });
        expect(back.accuracy.valueOf()).to.be.closeTo((10 * (0.9 + 0.9 + 1)) / 3, 1e-12);
        expect(back.toVector3().x).to.be.closeTo(130 + (40 - 130) * 0.9, 1e-12);
        expect(back.toVector3().y).to.be.closeTo(-120 + (60 + 120) * 0.9, 1e-12);
    });

    it('with height 0 reproduces the floor mapping exactly', () => {
        const plane = new PerspectivePlaneSpace(undefined, { camera, height: 0 }).unit(LengthUnit.CENTIMETER);
        const nested = videoSpace(plane);
        const floor = videoSpace();
        for (const [u, v] of [[0, 0], [1040, 800], [517.25, 33.5], [12, 790]]) {
            const p = new Absolute2DPosition(u, v, LengthUnit.CENTIMETER);
            p.accuracy = new Accuracy1D(7, LengthUnit.CENTIMETER);
            const a = nested.transform(p, { inverse: true });
            const b = floor.transform(p, { inverse: true });
            expect(a.toVector3()).to.deep.equal(b.toVector3());
            expect(a.accuracy.valueOf()).to.equal(b.accuracy.valueOf());
        }
        expect(plane.toObjectPlane(3, 4)).to.deep.equal({ x: 3, y: 4 });
    });

    it('round-trips through the serializer with its camera and height', () => {
        const plane = new PerspectivePlaneSpace(undefined, { camera, height: 2.1 }, 'pps-serial').unit(LengthUnit.CENTIMETER);
        const copy = DataSerializer.deserialize(DataSerializer.serialize(plane)) as PerspectivePlaneSpace;
        expect(copy).to.be.instanceOf(PerspectivePlaneSpace);
        expect(copy.camera!.toArray()).to.deep.equal([130, -120, 200]);
        expect(copy.objectHeight).to.equal(2.1);
        const p = new Absolute2DPosition(17, 33, LengthUnit.CENTIMETER);
        expect(copy.transform(p, { inverse: true }).toVector3()).to.deep.equal(plane.transform(p, { inverse: true }).toVector3());
    });

    it('rejects bad input with an InvalidValueError', () => {
        const bad: [string, any][] = [
            ['camera below the floor', { camera: { x: 0, y: 0, z: -1 }, height: 0 }],
            ['camera on the floor', { camera: { x: 0, y: 0, z: 0 }, height: 0 }],
            ['height equal to the camera height', { camera, height: 200 }],
            ['height above the camera', { camera, height: 250 }],
            ['NaN camera', { camera: { x: NaN, y: 0, z: 200 }, height: 2 }],
            ['infinite camera height', { camera: { x: 0, y: 0, z: Infinity }, height: 2 }],
            ['NaN height', { camera, height: NaN }],
            ['no camera', { height: 2 }],
            ['a height that is not a number', { camera, height: '2' }],
        ];
        for (const [why, options] of bad) expect(() => new PerspectivePlaneSpace(undefined, options), why).to.throw(InvalidValueError);
        const plane = new PerspectivePlaneSpace(undefined, { camera, height: 2 });
        expect(() => plane.translation(1, 2), 'translation').to.throw(InvalidValueError, /calibrate/);
        expect(() => plane.scale(1, 2), 'scale').to.throw(InvalidValueError, /calibrate/);
        expect(() => plane.rotation(0, 0, 1), 'rotation').to.throw(InvalidValueError, /calibrate/);
        expect(() => plane.perspective(undefined), 'perspective').to.throw(InvalidValueError, /calibrate/);
        // a failed calibrate leaves the space as it was
        expect(() => plane.calibrate({ camera, height: 300 })).to.throw(InvalidValueError);
        expect(plane.objectHeight).to.equal(2);
    });
    it('names what is wrong in each refused calibration', () => {
        const cases: [any, string][] = [
            [{ camera: { x: 0, y: 0, z: -1 }, height: 0 }, "The camera (z = -1) must be above the floor and the object's plane (0)"],
            [{ camera: { x: 0, y: 0, z: 0 }, height: -5 }, "The camera (z = 0) must be above the floor and the object's plane (-5)"],
            [{ camera: { x: 0, y: 0, z: 200 }, height: 200 }, "The camera (z = 200) must be above the floor and the object's plane (200)"],
            [{ camera: { x: NaN, y: 0, z: 200 }, height: 2 }, 'Invalid camera centre {"x":null,"y":0,"z":200}'],
            [{ camera: { x: '0', y: 0, z: 200 }, height: 2 }, 'Invalid camera centre {"x":"0","y":0,"z":200}'],
            [{ height: 2 }, 'Invalid camera centre undefined'],
            [undefined, 'Invalid camera centre undefined'],
            [{ camera: { x: 0, y: 0, z: 200 }, height: NaN }, 'Invalid object height NaN'],
            [{ camera: { x: 0, y: 0, z: 200 }, height: '2' }, 'Invalid object height 2'],
        ];
        for (const [options, message] of cases) {
            expect(() => new PerspectivePlaneSpace().calibrate(options), message).to.throw(InvalidValueError, message);
        }
    });

    it('uncalibrated it has no camera and maps points to themselves; calibrated, along the camera ray', () => {
        const plain = new PerspectivePlaneSpace();
        expect(plain.camera).to.equal(undefined);
        expect(plain.toObjectPlane(3, 4)).to.eql({ x: 3, y: 4 });
        // camera at (100, 50, 200), object plane at 50: f = 1 - 50/200 = 0.75
        const plane = new PerspectivePlaneSpace(undefined, { camera: { x: 100, y: 50, z: 200 }, height: 50 });
        expect(plane.toObjectPlane(180, 10)).to.eql({ x: 100 + 80 * 0.75, y: 50 - 40 * 0.75 });
        const c = plane.camera!;
        c.x = 0;
        expect(plane.camera!.x).to.equal(100); // a copy
    });
});
