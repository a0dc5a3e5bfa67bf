// The argument checks shared by both backends (plain functions; no backend loaded).
import { expect } from 'chai';
import { DegenerateWarpError, Homography, ImageTypeError } from '../src';
import {
    cachedKernel,
    describeCvError,
    finiteHomography,
    imageType,
    requireChannelCount,
    requireChannels,
    requireColor,
    requireColorConversion,
    requireHomography,
    requireKernel,
    requireSize,
    rotationCode,
} from '../src/backend/checks';

const image = (channels: number) => ({ channels, width: 4, height: 3 }) as any;

function thrown(f: () => unknown): Error & { input?: string } {
    try {
        f();
    } catch (e) {
        return e as Error;
    }
    return expect.fail('should throw');
}

describe('backend argument checks', () => {
    it('requireChannels names the operation, the allowed channels and the image', () => {
        expect(() => requireChannels(image(3), [3], 'blur')).to.not.throw();
        const e = thrown(() => requireChannels(image(4), [1, 3], 'blur', 'src'));
        expect(e).to.be.instanceOf(ImageTypeError);
        expect(e.message).to.equal('blur expects a 1-channel or 3-channel image as src, got a 4-channel 4x3 image');
        expect(e.input).to.equal('src');
        expect(thrown(() => requireChannels(image(1), [3], 'blur')).input).to.equal('image');
    });

    it('requireSize accepts positive whole sizes only', () => {
        expect(() => requireSize(1, 1, 'warp')).to.not.throw();
        for (const [w, h] of [
            [0, 1],
            [1, 0],
            [-1, 1],
            [1, -1],
            [1.5, 1],
            [1, 1.5],
        ]) {
            const e = thrown(() => requireSize(w, h, 'warp'));
            expect(e).to.be.instanceOf(DegenerateWarpError);
            expect(e.message).to.equal(`warp: the target size ${w}x${h} is empty or not whole pixels`);
            expect(e.input).to.equal('size');
        }
    });

    it('requireColor needs n finite values and pads to four', () => {
        expect(requireColor([1, 2, 3], 3, 'color')).to.deep.equal([1, 2, 3, 0]);
        expect(requireColor([1, 2, 3, 4, 5], 1, 'color')).to.deep.equal([1, 2, 3, 4]);
        for (const bad of [undefined, 5, [1, 2]]) {
            const e = thrown(() => requireColor(bad as any, 3, 'color'));
            expect(e).to.be.instanceOf(ImageTypeError);
            expect(e.message).to.equal(`color must have 3 values, got ${JSON.stringify(bad)}`);
            expect(e.input).to.equal('color');
        }
        expect(thrown(() => requireColor([1, NaN, 3], 3, 'lower')).message).to.equal('lower[1] is not a number');
    });

    it('requireKernel accepts whole sizes from 1 to 255', () => {
        expect(() => requireKernel(1, 'erode')).to.not.throw();
        expect(() => requireKernel(255, 'erode')).to.not.throw();
        for (const k of [0, 256, 2.5]) {
            const e = thrown(() => requireKernel(k, 'erode'));
            expect(e).to.be.instanceOf(ImageTypeError);
            expect(e.message).to.equal(`erode: kernel size must be an integer from 1 to 255, got ${k}`);
            expect(e.input).to.equal('kernelSize');
        }
    });

    it('cachedKernel makes a kernel once per size', () => {
        const cache = new Map<number, string>();
        let made = 0;
        const make = (size: number) => `k${size}#${++made}`;
        expect(cachedKernel(cache, 3, 'erode', make)).to.equal('k3#1');
        expect(cachedKernel(cache, 3, 'erode', make)).to.equal('k3#1');
        expect(cachedKernel(cache, 5, 'erode', make)).to.equal('k5#2');
        expect(() => cachedKernel(cache, 0, 'erode', make)).to.throw(ImageTypeError);
    });

    it('describeCvError, requireChannelCount, requireColorConversion, rotationCode, imageType', () => {
        expect(describeCvError(new Error('bad mat'))).to.equal('bad mat');
        expect(describeCvError(1234)).to.equal('1234');
        for (const c of [1, 3, 4]) expect(() => requireChannelCount(c)).to.not.throw();
        const count = thrown(() => requireChannelCount(2));
        expect(count.message).to.equal('channels must be 1, 3 or 4, got 2');
        expect(count.input).to.equal('channels');
        expect(() => requireColorConversion(image(1), 'GRAY2BGR')).to.not.throw();
        expect(() => requireColorConversion(image(3), 'BGR2GRAY')).to.not.throw();
        expect(thrown(() => requireColorConversion(image(3), 'GRAY2BGR')).message).to.equal(
            'cvtColor(GRAY2BGR) expects a 1-channel image as image, got a 3-channel 4x3 image',
        );
        const code = thrown(() => requireColorConversion(image(3), 'BGR2XYZ' as any));
        expect(code.message).to.equal('unsupported colour conversion BGR2XYZ');
        expect(code.input).to.equal('code');
        const cv = { ROTATE_90_CLOCKWISE: 0, ROTATE_180: 1, ROTATE_90_COUNTERCLOCKWISE: 2 };
        expect([90, 180, 270].map((d) => rotationCode(cv, d as any))).to.deep.equal([0, 1, 2]);
        const rotation = thrown(() => rotationCode(cv, 45 as any));
        expect(rotation.message).to.equal('rotation must be 90, 180 or 270 degrees, got 45');
        expect(rotation.input).to.equal('degrees');
        const types = { CV_8UC1: 0, CV_8UC3: 16, CV_8UC4: 24 };
        expect([1, 3, 4].map((c) => imageType(types, c as any))).to.deep.equal([0, 16, 24]);
    });

    it('finiteHomography and requireHomography', () => {
        expect(finiteHomography([1, 0, 0, 0, 1, 0, 0, 0, 1])).to.be.instanceOf(Homography);
        for (const bad of [NaN, Infinity]) {
            const e = thrown(() => finiteHomography([1, 0, 0, 0, 1, 0, 0, 0, bad]));
            expect(e).to.be.instanceOf(DegenerateWarpError);
            expect(e.message).to.equal('the perspective transform is singular');
            expect(e.input).to.equal('src');
        }
        expect(() => requireHomography(new Homography([1, 0, 0, 0, 1, 0, 0, 0, 1]))).to.not.throw();
        const e = thrown(() => requireHomography([1, 0, 0, 0, 1, 0, 0, 0, 1]));
        expect(e).to.be.instanceOf(DegenerateWarpError);
        expect(e.message).to.equal('M is not a Homography');
        expect(e.input).to.equal('M');
    });
});
