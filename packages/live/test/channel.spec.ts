import { expect } from 'chai';
import type { Socket } from 'socket.io';
import { PageChannel, PageChannelLimits, TickShared, TrackStore } from '../src';
import type { ModelMonitor } from '../src';

/** A page's socket that keeps what was emitted and lets the test acknowledge it. */
class RecordingSocket {
    public readonly updates: { update: any; text: string; ack: () => void }[] = [];
    public emit(event: string, text: string, ack: () => void): boolean {
        expect(event).to.equal('update');
        this.updates.push({ update: JSON.parse(text), text, ack });
        return true;
    }
}

/** What PageChannel reads of a monitor: its tracks, and the last frame through a node. */
class Monitor {
    public readonly tracks = new TrackStore(100, 8);
    public frames = new Map<number, { node: string; count: number }>();
    public throughCount(i: number): number {
        return this.frames.get(i)?.count ?? 0;
    }
    public lastFrame(i: number): { node: string; count: number } | undefined {
        return this.frames.get(i);
    }
    /** A track with n samples at t = 1..n (x = t). */
    public track(name: string, n: number, start = 1): number {
        const id = this.tracks.id(name, name, name, undefined, true);
        for (let t = start; t < start + n; t++) this.tracks.append(id, [t, t, 0, 0, 0, 0, 0]);
        return id;
    }
}

const limits = (l: Partial<PageChannelLimits> = {}): PageChannelLimits => ({ window: 2, pointsPerTrack: 5, pointsPerUpdate: 8, stallTimeout: 1000, ...l });
const shared = (state: TickShared['state'] = 'running'): TickShared => ({ now: 42, state, nodes: [[1]], edges: [2] });

function channel(l?: Partial<PageChannelLimits>) {
    const socket = new RecordingSocket();
    const monitor = new Monitor();
    const page = new PageChannel(socket as unknown as Socket, limits(l));
    const tick = (wallNow = 0, state: TickShared['state'] = 'running') => page.tick(monitor as unknown as ModelMonitor, shared(state), wallNow);
    return { socket, monitor, page, tick };
}

/** [track id, skipped, number of samples, first t] of each track in an update. */
const summary = (u: any) => u.samples.map(([id, skipped, s]: [number, number, number[]]) => [id, skipped, s.length / 7, s[0]]);

describe('PageChannel (one page: its window, cursors and budget, without a server)', () => {
    it('the first update: the tick counters, the new tracks, at most pointsPerTrack samples per track, the newest ones', () => {
        const c = channel();
        c.monitor.track('a', 7);
        expect(c.tick()).to.equal(true);
        const u = c.socket.updates[0].update;
        expect([u.seq, u.now, u.state, u.nodes, u.edges]).to.deep.equal([1, 42, 'running', [[1]], [2]]);
        expect(u.newTracks.map((t: any) => t.source)).to.deep.equal(['a']);
        expect(summary(u)).to.deep.equal([[0, 2, 5, 3]]); // the newest 5 of 7, the 2 before them skipped
        expect([c.page.sent, c.page.inFlight, c.page.bytesInFlight]).to.deep.equal([1, 1, c.socket.updates[0].text.length]);
        expect(c.page.selected).to.equal(-1);
    });

    it('an update carries only what is new since the last one, and announces only new tracks', () => {
        const c = channel({ window: 5 });
        c.monitor.track('a', 2);
        c.tick();
        c.monitor.tracks.append(0, [3, 3, 0, 0, 0, 0, 0]);
        c.monitor.track('b', 1, 10);
        c.tick();
        const u = c.socket.updates[1].update;
        expect(u.seq).to.equal(2);
        expect(u.newTracks.map((t: any) => t.source)).to.deep.equal(['b']);
        expect(summary(u)).to.deep.equal([
            [0, 0, 1, 3],
            [1, 0, 1, 10],
        ]);
        c.tick();
        const third = c.socket.updates[2].update;
        expect([third.seq, third.samples, third.newTracks]).to.deep.equal([3, [], undefined]);
    });

    it('pointsPerUpdate is shared by the tracks in order; a track left out gets its samples in a later update', () => {
        const c = channel({ window: 5, pointsPerTrack: 5, pointsPerUpdate: 8 });
        c.monitor.track('a', 5);
        c.monitor.track('b', 5);
        c.monitor.track('c', 5);
        c.tick();
        // a: 5, b: the 3 left of the budget (the newest 3, 2 skipped), c: none
        expect(summary(c.socket.updates[0].update)).to.deep.equal([
            [0, 0, 5, 1],
            [1, 2, 3, 3],
        ]);
        c.tick();
        expect(summary(c.socket.updates[1].update)).to.deep.equal([[2, 0, 5, 1]]);
    });

    it('a full window: no update, counted as skipped; an acknowledgement opens it once, however often it comes', () => {
        const c = channel({ window: 2 });
        c.monitor.track('a', 1);
        c.tick(0);
        c.tick(0);
        expect([c.socket.updates.length, c.page.inFlight]).to.deep.equal([2, 2]);
        expect(c.tick(10)).to.equal(true);
        expect([c.socket.updates.length, c.page.skipped]).to.deep.equal([2, 1]);
        const first = c.socket.updates[0];
        first.ack();
        first.ack();
        expect([c.page.inFlight, c.page.bytesInFlight]).to.deep.equal([1, c.socket.updates[1].text.length]);
        c.tick(20);
        expect([c.socket.updates.length, c.page.inFlight, c.page.sent]).to.deep.equal([3, 2, 3]);
        c.socket.updates[1].ack();
        c.socket.updates[2].ack();
        expect([c.page.inFlight, c.page.bytesInFlight]).to.deep.equal([0, 0]);
    });

    it('stalled: true up to exactly stallTimeout after the window filled, false after; a send in between starts the clock again', () => {
        const c = channel({ window: 1, stallTimeout: 1000 });
        c.tick(0);
        expect(c.tick(500)).to.equal(true); // blocked since 500
        expect(c.tick(1500)).to.equal(true); // exactly 1000 ms
        expect(c.tick(1501)).to.equal(false);
        c.socket.updates[0].ack();
        expect(c.tick(1600)).to.equal(true); // sent: no longer blocked
        expect(c.tick(2000)).to.equal(true); // blocked since 2000
        expect(c.tick(3000)).to.equal(true);
        expect(c.tick(3001)).to.equal(false);
        // blocked from wall-clock time 0: the clock starts at 0, not at the next blocked tick
        const z = channel({ window: 1, stallTimeout: 1000 });
        z.tick(0);
        expect(z.tick(0)).to.equal(true);
        expect(z.tick(1000)).to.equal(true);
        expect(z.tick(1001)).to.equal(false);
    });

    it('the selected node: its last frame once per new frame; select() and reset() send it again', () => {
        const c = channel({ window: 10 });
        c.monitor.frames.set(1, { node: 'fusion', count: 3 });
        c.tick();
        expect(c.socket.updates[0].update.frame).to.equal(undefined); // nothing selected
        c.page.select(1);
        c.tick();
        expect(c.socket.updates[1].update.frame).to.deep.equal({ node: 'fusion', count: 3 });
        c.tick();
        expect(c.socket.updates[2].update.frame).to.equal(undefined); // the same frame
        c.monitor.frames.set(1, { node: 'fusion', count: 4 });
        c.tick();
        expect(c.socket.updates[3].update.frame).to.deep.equal({ node: 'fusion', count: 4 });
        c.page.select(1);
        c.tick();
        expect(c.socket.updates[4].update.frame).to.deep.equal({ node: 'fusion', count: 4 });
        // node 0 is a node too; a node without a frame yet sends none
        c.page.select(0);
        c.tick();
        expect(c.socket.updates[5].update.frame).to.equal(undefined);
        c.page.reset();
        expect(c.page.selected).to.equal(-1);
        // `selected` set directly (a public field): a new channel, and one after reset(), have sent no frame yet
        for (const fresh of [channel({ window: 10 }), c]) {
            fresh.monitor.frames.set(0, { node: 'in', count: 1 });
            fresh.page.selected = 0;
            fresh.tick();
            expect(fresh.socket.updates[fresh.socket.updates.length - 1].update.frame).to.deep.equal({ node: 'in', count: 1 });
        }
    });

    it('reset(): every track again from its kept history, announced again', () => {
        const c = channel({ window: 10 });
        c.monitor.track('a', 3);
        c.tick();
        c.page.reset();
        c.tick();
        const u = c.socket.updates[1].update;
        expect(u.newTracks.map((t: any) => t.source)).to.deep.equal(['a']);
        expect(summary(u)).to.deep.equal([[0, 0, 3, 1]]);
    });

    it('after the model ended: one update that says so, then none while nothing is new; a new sample, track or frame is sent', () => {
        const c = channel({ window: 10 });
        c.monitor.track('a', 1);
        c.tick(0, 'running');
        c.tick(0, 'ended');
        expect(c.socket.updates.map((u) => u.update.state)).to.deep.equal(['running', 'ended']);
        expect(c.tick(0, 'ended')).to.equal(true);
        expect(c.socket.updates.length).to.equal(2);
        c.monitor.tracks.append(0, [2, 2, 0, 0, 0, 0, 0]);
        c.tick(0, 'ended');
        expect(summary(c.socket.updates[2].update)).to.deep.equal([[0, 0, 1, 2]]);
        c.monitor.track('b', 1);
        c.tick(0, 'ended');
        expect(c.socket.updates[3].update.newTracks.map((t: any) => t.source)).to.deep.equal(['b']);
        c.page.select(0);
        c.monitor.frames.set(0, { node: 'in', count: 1 });
        c.tick(0, 'ended');
        expect(c.socket.updates[4].update.frame).to.deep.equal({ node: 'in', count: 1 });
        c.tick(0, 'ended');
        expect(c.socket.updates.length).to.equal(5);
        // a reset (a new model) sends the ended state again
        c.page.reset();
        c.tick(0, 'ended');
        expect(c.socket.updates.length).to.equal(6);
        // the ticks that sent nothing took no number: the page sees 1, 2, 3 ... without a gap
        expect(c.socket.updates.map((u) => u.update.seq)).to.deep.equal([1, 2, 3, 4, 5, 6]);
    });

    it('a reset after the model ended sends the ended state again, also when there is nothing else to send', () => {
        const c = channel({ window: 10 });
        c.tick(0, 'ended');
        c.tick(0, 'ended');
        expect(c.socket.updates.length).to.equal(1);
        c.page.reset();
        c.tick(0, 'ended');
        expect(c.socket.updates.map((u) => [u.update.state, u.update.samples])).to.deep.equal([
            ['ended', []],
            ['ended', []],
        ]);
    });
});
