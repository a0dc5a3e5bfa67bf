import { SpheroPacket } from './SpheroPacket';
import { SpheroPacketCodec } from './SpheroPacketCodec';
import { SpheroChecksumError } from './SpheroChecksumError';

/** Counters kept by a `SpheroPacketDecoder`. */
export interface SpheroDecoderStats {
    /** Bytes outside any packet, including the bytes of packets cut short by a new start byte. */
    garbageBytes: number;
    /** Complete packets whose checksum did not match (dropped). */
    badChecksums: number;
    /** Packets dropped for bad structure: invalid escape, too short, too long, cut short (each packet counted once). */
    malformedPackets: number;
    /** Packets decoded successfully. */
    decodedPackets: number;
}

/** What kind of invalid input a decoder saw, as passed to `onInvalid`. */
export type SpheroDecoderProblem = 'garbage' | 'checksum' | 'malformed';

/** Options of a `SpheroPacketDecoder`. */
export interface SpheroDecoderOptions {
    /** Longest escaped packet accepted, in bytes; longer ones are dropped as malformed. Default 1024. */
    maxPacketLength?: number;
    /** Called for every problem (for logging; the counters are kept either way). */
    onInvalid?: (problem: SpheroDecoderProblem, detail: string) => void;
}

/**
 * Streaming Sphero API v2 decoder: feed it arbitrary chunks, get whole packets back.
 *
 * It resynchronises on the next start byte (0x8D) after garbage, drops packets with a bad
 * checksum or a bad escape, and counts every problem in `stats`. It never throws on bad input.
 *
 * @example
 * const decoder = new SpheroPacketDecoder();
 * transport.on('data', (chunk) => decoder.push(chunk).forEach(handle));
 */
export class SpheroPacketDecoder {
    /** Counters, updated by `push`. */
    readonly stats: SpheroDecoderStats = { garbageBytes: 0, badChecksums: 0, malformedPackets: 0, decodedPackets: 0 };
    private readonly maxLength: number;
    private readonly onInvalid?: (problem: SpheroDecoderProblem, detail: string) => void;
    private inPacket = false;
    private escaping = false;
    private broken = false;
    private rawLength = 0;
    private body: number[] = [];
    private garbageRun = 0;

    /**
     * @param options limits and a problem callback
     */
    constructor(options: SpheroDecoderOptions = {}) {
        this.maxLength = options.maxPacketLength ?? 1024;
        this.onInvalid = options.onInvalid;
    }

    /**
     * Feeds a chunk of bytes.
     * @param chunk any number of bytes, possibly splitting packets anywhere
     * @returns the packets completed by this chunk, in order
     */
    push(chunk: ArrayLike<number>): SpheroPacket[] {
        const out: SpheroPacket[] = [];
        for (let i = 0; i < chunk.length; i++) {
            const b = chunk[i] & 0xff;
            if (b === SpheroPacketCodec.START) {
                if (this.inPacket) {
                    this.stats.garbageBytes += this.rawLength;
                    // a packet already counted as broken (bad escape, too long) is one problem, not two
                    if (!this.broken) this.malformed('packet cut short by a new start byte');
                }
                this.flushGarbage();
                this.begin();
                continue;
            }
            if (!this.inPacket) {
                this.stats.garbageBytes++;
                this.garbageRun++;
                continue;
            }
            this.rawLength++;
            // the end byte counts towards the length too (maxPacketLength is the whole packet)
            if (!this.broken && this.rawLength > this.maxLength) {
                this.broken = true;
                this.malformed(`packet longer than ${this.maxLength} bytes`);
            }
            if (b === SpheroPacketCodec.END) {
                this.finish(out);
                continue;
            }
            if (this.broken) continue;
            if (this.escaping) {
                this.escaping = false;
                const original = SpheroPacketCodec.unescape(b);
                if (original === undefined) {
                    this.broken = true;
                    this.malformed(`invalid escaped byte 0x${b.toString(16)}`);
                } else this.body.push(original);
            } else if (b === SpheroPacketCodec.ESCAPE) {
                this.escaping = true;
            } else {
                this.body.push(b);
            }
        }
        this.flushGarbage();
        return out;
    }

    /** Forgets a partial packet (counters are kept). */
    reset(): void {
        this.inPacket = false;
        this.escaping = false;
        this.broken = false;
        this.body = [];
        this.rawLength = 0;
    }

    /** True while the decoder holds part of a packet. */
    get pending(): boolean {
        return this.inPacket;
    }

    private begin(): void {
        this.inPacket = true;
        this.escaping = false;
        this.broken = false;
        this.body = [];
        this.rawLength = 1;
    }

    private finish(out: SpheroPacket[]): void {
        const body = this.body;
        const broken = this.broken || this.escaping;
        if (this.escaping && !this.broken) this.malformed('escape byte before end of packet');
        this.reset();
        if (broken) return;
        try {
            out.push(SpheroPacketCodec.parseBody(body));
            this.stats.decodedPackets++;
        } catch (e) {
            if (e instanceof SpheroChecksumError) {
                this.stats.badChecksums++;
                this.onInvalid?.('checksum', e.message);
            } else {
                this.malformed((e as Error).message);
            }
        }
    }

    private malformed(detail: string): void {
        this.stats.malformedPackets++;
        this.onInvalid?.('malformed', detail);
    }

    private flushGarbage(): void {
        if (this.garbageRun > 0) {
            const n = this.garbageRun;
            this.garbageRun = 0;
            this.onInvalid?.('garbage', `${n} byte(s) outside a packet`);
        }
    }
}
