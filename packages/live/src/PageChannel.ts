import type { Socket } from 'socket.io';
import type { ModelMonitor } from './ModelMonitor';
import { UpdateMessage, SAMPLE_SIZE } from './protocol';
import { roundSamples } from './samples';

/** Limits of one page's channel. */
export interface PageChannelLimits {
    /** Updates sent and not yet acknowledged, at most. */
    window: number;
    /** Newest samples per track in one update, at most. */
    pointsPerTrack: number;
    /** Samples in one update, at most (over all tracks). */
    pointsPerUpdate: number;
    /** Wall-clock ms a page may leave its updates unacknowledged before it is disconnected. */
    stallTimeout: number;
}

/** What every page of one tick shares: computed once per tick. */
export interface TickShared {
    now: number;
    state: 'running' | 'ended';
    nodes: number[][];
    edges: number[];
}

/**
 * One connected page: its cursor in every track, its selected node, and its window of
 * unacknowledged updates. A page that does not acknowledge gets no new updates (they are not
 * queued: the next one it gets carries the newest positions and counters, and at most
 * `pointsPerTrack` of the samples it missed), so a stalled page holds at most `window` updates
 * in the server's memory, and is disconnected after `stallTimeout`.
 */
export class PageChannel {
    /** The page's socket. */
    public readonly socket: Socket;
    /** Index of the selected node, or -1. */
    public selected = -1;
    /** Updates in flight (sent, not acknowledged). */
    public inFlight = 0;
    /** Characters of the updates in flight. */
    public bytesInFlight = 0;
    /** Updates not sent because the window was full. */
    public skipped = 0;
    /** Updates sent. */
    public sent = 0;
    private readonly _limits: PageChannelLimits;
    private _cursors: number[] = [];
    private _announced = 0;
    private _frameSent = -1;
    private _seq = 0;
    private _blockedSince = -1;
    private _endedSent = false;

    /**
     * @param socket the page's socket
     * @param limits the bounds of the channel
     */
    constructor(socket: Socket, limits: PageChannelLimits) {
        this.socket = socket;
        this._limits = limits;
    }

    /** Start over with a (new) model: every track from its kept history. */
    public reset(): void {
        this._cursors = [];
        this._announced = 0;
        this._frameSent = -1;
        this._endedSent = false;
        this.selected = -1;
    }

    /** Select a node (index) for the frame panel, or -1. */
    public select(index: number): void {
        this.selected = index;
        this._frameSent = -1;
    }

    /**
     * Send an update if the window allows.
     * @param monitor the model's monitor
     * @param shared counters of this tick
     * @param wallNow wall-clock ms
     * @returns false when the page has stalled for longer than `stallTimeout` (the caller disconnects it)
     */
    public tick(monitor: ModelMonitor, shared: TickShared, wallNow: number): boolean {
        if (this.inFlight >= this._limits.window) {
            this.skipped++;
            if (this._blockedSince < 0) this._blockedSince = wallNow;
            return wallNow - this._blockedSince <= this._limits.stallTimeout;
        }
        this._blockedSince = -1;
        const update = this.build(monitor, shared);
        if (!update) return true;
        const text = JSON.stringify(update);
        this.inFlight++;
        this.bytesInFlight += text.length;
        this.sent++;
        let acked = false;
        this.socket.emit('update', text, () => {
            if (acked) return; // a page that acknowledges twice does not open the window wider
            acked = true;
            this.inFlight--;
            this.bytesInFlight -= text.length;
        });
        return true;
    }

    /** The next update, or undefined when there is nothing new after the model ended. */
    private build(monitor: ModelMonitor, shared: TickShared): UpdateMessage | undefined {
        const tracks = monitor.tracks;
        const samples: UpdateMessage['samples'] = [];
        let budget = this._limits.pointsPerUpdate;
        for (let id = 0; id < tracks.tracks.length && budget > 0; id++) {
            const from = this._cursors[id] ?? 0;
            const total = tracks.total(id);
            if (total <= from) continue;
            const max = Math.min(this._limits.pointsPerTrack, budget);
            const { skipped, samples: s } = tracks.since(id, from, max);
            roundSamples(s);
            samples.push([id, skipped, s]);
            budget -= s.length / SAMPLE_SIZE;
            this._cursors[id] = total;
        }
        const update: UpdateMessage = {
            seq: this._seq + 1, // counted below, once the update is known to go out
            now: shared.now,
            state: shared.state,
            nodes: shared.nodes,
            edges: shared.edges,
            samples,
        };
        if (tracks.tracks.length > this._announced) {
            update.newTracks = tracks.tracks.slice(this._announced);
            this._announced = tracks.tracks.length;
        }
        if (this.selected >= 0 && monitor.throughCount(this.selected) !== this._frameSent) {
            const frame = monitor.lastFrame(this.selected);
            if (frame) {
                update.frame = frame;
                this._frameSent = frame.count;
            }
        }
        if (shared.state === 'ended') {
            if (this._endedSent && samples.length === 0 && !update.frame && !update.newTracks) return undefined;
            this._endedSent = true;
        }
        // seq numbers the updates a page gets, without gaps: a page can tell a lost one
        this._seq = update.seq;
        return update;
    }
}
