import type { Logger, ReferenceSpace } from '@openhps/core';
import type { ModelMonitorOptions } from './ModelMonitor';

/** A floor plan for the page. */
export interface FloorPlan {
    /**
     * Bounds of the floor in the global space, in metres: the area the page shows (a grid with
     * metre labels). Default: fitted to the positions seen.
     */
    bounds?: { minX: number; minY: number; maxX: number; maxY: number };
    /**
     * An image of the floor: a file path (PNG, JPEG, SVG or WebP, at most 20 MB), drawn under the
     * positions with {@link space}.
     */
    image?: string;
    /**
     * The image's reference space: it maps global coordinates to image pixels (x right, y down),
     * like the paper's video space. Required with an image.
     */
    space?: ReferenceSpace;
}

/** Options of a {@link LiveServer}. Every field is optional. */
export interface LiveServerOptions extends ModelMonitorOptions {
    /** TCP port; 0 picks a free one (read {@link LiveServer.port} after start). Default 8080. */
    port?: number;
    /**
     * Address to bind. Default `127.0.0.1` (this machine only). Any other address needs a
     * {@link token}.
     */
    host?: string;
    /**
     * A secret every request must carry: `?token=` on the page's URL (which then sets a cookie for
     * the page's other requests), or an `Authorization: Bearer` header; socket.io clients in Node.js
     * pass `query: { token }`. `true` makes a random one (see {@link LiveServer.url}).
     * Required when {@link host} is not a loopback address. Default: none on loopback.
     */
    token?: string | true;
    /** The floor plan. Default: the bounds of the positions seen, without an image. */
    floorPlan?: FloorPlan;
    /** Updates per second sent to each page; 0 sends updates only on {@link LiveServer.flush}. Default 20. */
    updateHz?: number;
    /** Pages connected at the same time, at most; further ones are refused. Default 16. */
    maxPages?: number;
    /** Updates a page may leave unacknowledged before it gets no more. Default 2. */
    window?: number;
    /** Wall-clock ms a page may leave its updates unacknowledged before it is disconnected. Default 30000. */
    stallTimeout?: number;
    /** Newest samples per track in one update, at most (a page that missed more gets a gap). Default 256. */
    pointsPerTrack?: number;
    /** Samples in one update over all tracks, at most. Default 4096. */
    pointsPerUpdate?: number;
    /** Messages per second a page may send (bursts of twice as many); more closes its connection. Default 20. */
    messageRate?: number;
    /** Trail length the page draws, in samples per track. Default 300. */
    trailPoints?: number;
    /** Where warnings go (a missing core bundle, a refused page). Default `console.warn`. */
    logger?: Logger;
    /** Path of the core's UMD bundle. Default: `@openhps/core/web` (build it with `npm run build:web`). */
    coreBundle?: string;
}
