// A calibrated camera: blobs mapped onto the plane of the ball's centre instead of the floor.
import {
    Absolute2DPosition,
    AngleUnit,
    DataObject,
    Euler,
    LengthUnit,
    PerspectivePlaneSpace,
    ReferenceSpace,
} from '@openhps/core';

// the paper's video space: warped pixels (4 per cm) to floor cm, nested in `parent`
const videoSpace = (parent?: ReferenceSpace) =>
    new ReferenceSpace(parent)
        .translation(1040, 800)
        .rotation(new Euler(180, 180, 0, 'ZXY', AngleUnit.DEGREE))
        .scale(4, 4);

// the camera hangs 2 m up, 1.2 m in front of the area; the ball's centre is 2.1 cm above the floor
const camera = { x: 130, y: -120, z: 200 };
const plane = new PerspectivePlaneSpace(undefined, { camera, height: 2.1 }).unit(LengthUnit.CENTIMETER);
const calibrated = videoSpace(plane);
const floor = videoSpace();

// the ball at the far corner (0, 200) cm: the camera's ray through its centre meets the floor here
const k = camera.z / (camera.z - 2.1);
const seen = { x: camera.x + (0 - camera.x) * k, y: camera.y + (200 - camera.y) * k };
// the blob's pixel in the warped (top-down) image
const pixel = floor.transform(new Absolute2DPosition(seen.x, seen.y, LengthUnit.CENTIMETER));
console.log(`blob at pixel (${pixel.x.toFixed(1)}, ${pixel.y.toFixed(1)})`);

for (const [name, space] of [['floor plane', floor], ['calibrated', calibrated]] as const) {
    const ball = new DataObject('ball');
    ball.setPosition(pixel, space);
    const p = ball.getPosition()!.toVector3(LengthUnit.CENTIMETER);
    console.log(`${name}: (${p.x.toFixed(2)}, ${p.y.toFixed(2)}) cm, ${Math.hypot(p.x, p.y - 200).toFixed(2)} cm from the ball`);
}
