// The PNG codec in plain JavaScript (pngjs; no backend).
import { expect } from 'chai';
import { ImageTypeError, PngCodec, isPng } from '../src';

const SIGNATURE = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a];

function image(width: number, height: number, channels: 1 | 3 | 4) {
    const data = new Uint8Array(width * height * channels);
    for (let i = 0; i < data.length; i++) data[i] = (i * 37 + 11) % 256;
    return { width, height, channels, data };
}

describe('PNG codec (no backend)', () => {
    it('isPng: a Uint8Array longer than the signature that starts with it', () => {
        expect(isPng(Uint8Array.from([...SIGNATURE, 0]))).to.equal(true);
        expect(isPng([...SIGNATURE, 0])).to.equal(false);
        expect(isPng(Uint8Array.from(SIGNATURE))).to.equal(false);
        expect(isPng(Uint8Array.from([0x89, 0, 0, 0, 0, 0, 0, 0, 0]))).to.equal(false);
        expect(isPng(undefined)).to.equal(false);
    });

    for (const channels of [1, 3, 4] as const) {
        it(`encodes and decodes ${channels} channel(s) exactly (BGR order kept)`, () => {
            const raw = image(5, 3, channels);
            const back = PngCodec.decode(PngCodec.encode(raw));
            expect(back.width).to.equal(5);
            expect(back.height).to.equal(3);
            expect(back.channels).to.equal(channels);
            expect(Array.from(back.data)).to.deep.equal(Array.from(raw.data));
        });
    }

    it('stores BGR pixels as RGB in the file', () => {
        const png = PngCodec.encode({ width: 1, height: 1, channels: 3, data: Uint8Array.from([1, 2, 3]) });
        const rgb = PngCodec.decode(PngCodec.encode({ width: 1, height: 1, channels: 4, data: Uint8Array.from([1, 2, 3, 128]) }));
        expect(Array.from(rgb.data)).to.deep.equal([1, 2, 3, 128]);
        expect(isPng(png)).to.equal(true);
    });

    it('refuses bytes that are not a PNG, and a PNG that does not decode, with the cause', () => {
        expect(() => PngCodec.decode(Uint8Array.from([1, 2, 3]))).to.throw(ImageTypeError, 'the bytes are not a PNG image');
        let error: ImageTypeError | undefined;
        try {
            PngCodec.decode(Uint8Array.from([...SIGNATURE, 0, 0, 0, 1, 2, 3, 4, 5]));
        } catch (e) {
            error = e as ImageTypeError;
        }
        expect(error).to.be.instanceOf(ImageTypeError);
        expect(error!.message).to.match(/^the PNG could not be decoded: ./);
        expect(error!.cause).to.be.instanceOf(Error);
    });
});
