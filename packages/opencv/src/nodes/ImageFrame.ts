import { DataFrame, DataObject, SerializableMember, SerializableObject } from '@openhps/core';
import type { CvImage } from '../backend/CvImage';
import type { OpenCVBackend } from '../backend/OpenCVBackend';
import type { RawImage, Channels } from '../backend/RawImage';
import type { Rect } from '../backend/Contour';
import { OpenCV } from '../OpenCV';
import { ImageTypeError } from '../errors/ImageTypeError';

/** Where an image cut from a bigger one lies in it: the part (x, y, width, height) of a `fullWidth` x `fullHeight` image. */
export interface ImageRegion extends Rect {
    readonly fullWidth: number;
    readonly fullHeight: number;
}

/** How images are written when a frame is serialised (e.g. to cross to a worker or a remote model). */
export type ImageSerialization = 'raw' | 'png';

interface SerializedImage {
    format: ImageSerialization;
    width: number;
    height: number;
    channels: number;
    data: Uint8Array;
}

/**
 * A frame holding one image (an OpenCV image of the loaded backend). Serialised with its image
 * as raw bytes (exact, the default) or as PNG (`ImageFrame.serialization = 'png'`, smaller).
 *
 * @example
 * ```ts
 * const frame = new ImageFrame(camera, image);
 * frame.image.findContours(OpenCV.RETR_EXTERNAL, OpenCV.CHAIN_APPROX_SIMPLE);
 * ```
 */
@SerializableObject({ name: 'ImageFrame' })
export class ImageFrame extends DataFrame {
    /** How images are serialised (process-wide). */
    public static serialization: ImageSerialization = 'raw';
    private _image?: CvImage;
    private _raw?: RawImage;
    private _png?: Uint8Array;
    /**
     * When the image is only a part of the whole image (the region of a {@link RegionTracker}), where
     * it lies: a pixel (x, y) of the image is (x + region.x, y + region.y) of the whole one.
     * `undefined` (default): the image is whole. Nodes that resize or rotate make the image whole.
     */
    @SerializableMember({ type: Object })
    public region?: ImageRegion;

    constructor(source?: DataObject, image?: CvImage) {
        super(source);
        this._image = image;
    }

    /** The image. After deserialisation it is rebuilt on the default backend (`OpenCV.load()`) on first use. */
    public get image(): CvImage {
        if (!this._image && (this._raw || this._png)) this._image = this.imageOn(OpenCV.backend);
        return this._image as CvImage;
    }

    public set image(image: CvImage) {
        this._image = image;
        this._raw = undefined;
        this._png = undefined;
    }

    /** The image on a given backend (a deserialised image is decoded there). */
    public imageOn(backend: OpenCVBackend): CvImage {
        if (this._image && this._image.backend === backend) return this._image;
        if (this._raw) return backend.fromRaw(this._raw);
        if (this._png) return backend.decodePng(this._png);
        if (this._image) return backend.fromRaw(this._image.toRaw());
        throw new ImageTypeError('the frame has no image', 'image');
    }

    /** Whether the frame holds an image. */
    public get hasImage(): boolean {
        return this._image !== undefined || this._raw !== undefined || this._png !== undefined;
    }

    // the size and channels of a deserialised PNG, known before it is decoded
    private _size?: { width: number; height: number; channels: number };

    /** Image width in pixels. */
    public get width(): number {
        return this._image?.width ?? this._raw?.width ?? this._size?.width ?? 0;
    }

    /** Image height in pixels. */
    public get height(): number {
        return this._image?.height ?? this._raw?.height ?? this._size?.height ?? 0;
    }

    /** The serialised image. @internal */
    @SerializableMember({ type: Object, name: 'image' })
    public get serializedImage(): SerializedImage | undefined {
        if (!this.hasImage) return undefined;
        const format = ImageFrame.serialization;
        if (format === 'png' && this._image) {
            return {
                format,
                width: this.width,
                height: this.height,
                channels: this._image.channels,
                data: this._image.backend.encodePng(this._image),
            };
        }
        if (this._png && !this._image) {
            return { format: 'png', width: this.width, height: this.height, channels: this._size!.channels, data: this._png };
        }
        const raw = this._raw ?? this._image!.toRaw();
        return { format: 'raw', width: raw.width, height: raw.height, channels: raw.channels, data: raw.data };
    }

    public set serializedImage(s: SerializedImage | undefined) {
        if (!s) return;
        const data = s.data instanceof Uint8Array ? s.data : decodeBytes(s.data);
        if (s.format === 'png') {
            this._png = data;
            this._size = { width: s.width, height: s.height, channels: s.channels };
            return;
        }
        if (data.length !== s.width * s.height * s.channels) {
            throw new ImageTypeError(
                `serialised image has ${data.length} bytes, ${s.width}x${s.height}x${s.channels} needs ${s.width * s.height * s.channels}`,
                'image',
            );
        }
        this._raw = { width: s.width, height: s.height, channels: s.channels as Channels, data };
    }

    /** Free the image's memory (needed on the WASM backend). */
    public release(): void {
        this._image?.release();
        this._image = undefined;
        this._raw = undefined;
        this._png = undefined;
        this._size = undefined;
    }

    public clone(): this {
        const image = this._image;
        const raw = this._raw;
        this._image = undefined;
        this._raw = undefined;
        try {
            const copy = super.clone();
            copy._image = image?.clone();
            // a copy of the bytes (Buffer's slice() would be a view of the same memory)
            copy._raw = raw ? { ...raw, data: new Uint8Array(raw.data) } : undefined;
            return copy;
        } finally {
            this._image = image;
            this._raw = raw;
        }
    }
}

function decodeBytes(v: unknown): Uint8Array {
    if (typeof v === 'string') return new Uint8Array(Buffer.from(v, 'base64'));
    if (v && typeof v === 'object' && typeof (v as any).__bytes === 'string')
        return new Uint8Array(Buffer.from((v as any).__bytes, 'base64'));
    throw new ImageTypeError('serialised image data is not base64 bytes', 'image');
}
