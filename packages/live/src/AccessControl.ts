import { createHash, randomBytes, timingSafeEqual } from 'crypto';
import type { IncomingMessage } from 'http';
import { isIP } from 'net';
import { LiveConfigError } from './errors';

/** The cookie that carries the token after the page was opened with `?token=`. */
export const TOKEN_COOKIE = 'openhps-live';

/** The longest token (and the longest candidate that is compared with it). */
const MAX_TOKEN = 256;

/** Whether an address is this machine only. */
export function isLoopback(host: string): boolean {
    return host === 'localhost' || host === '::1' || /^127\.\d+\.\d+\.\d+$/.test(host);
}

/**
 * Who may use a {@link LiveServer}: requests with the token (when one is set); on a loopback
 * address only requests that name this machine as their host (a web page elsewhere cannot reach
 * the view through DNS rebinding); and only requests whose origin, when they have one, is the
 * server itself (a web page elsewhere cannot open its socket).
 */
export class AccessControl {
    /** The token, if one is required. */
    public readonly token?: string;
    private readonly _digest?: Buffer;
    private readonly _loopback: boolean;
    private _hosts = new Set<string>();

    /**
     * @param host the bound address
     * @param token the token (8 to 256 printable characters without spaces), `true` for a random one, undefined for none
     * @throws LiveConfigError when the token is not such a string, or `host` is not loopback and there is no token
     */
    constructor(host: string, token: string | true | undefined) {
        if (token === true) token = randomBytes(24).toString('base64url');
        // at most MAX_TOKEN: a longer one could never match (tokenMatches does not hash longer candidates)
        if (
            token !== undefined &&
            (typeof token !== 'string' || token.length < 8 || token.length > MAX_TOKEN || !/^[\x21-\x7e]+$/.test(token))
        ) {
            throw new LiveConfigError(`the token must be 8 to ${MAX_TOKEN} printable characters without spaces`);
        }
        this._loopback = isLoopback(host);
        if (!this._loopback && token === undefined) {
            throw new LiveConfigError(
                `binding the live view to ${host} exposes the model beyond this machine: give a token (token: "..." or token: true), or bind 127.0.0.1`,
            );
        }
        // every interface (0.0.0.0, ::) is an IP address too
        if (isIP(host) === 0 && !this._loopback) {
            throw new LiveConfigError(`host must be an IP address or localhost, not "${host}"`);
        }
        this.token = token;
        this._digest = token === undefined ? undefined : digest(token);
    }

    /** Set the port once bound (the allowed Host headers on loopback). */
    public bound(port: number): void {
        this._hosts = new Set([`127.0.0.1:${port}`, `localhost:${port}`, `[::1]:${port}`]);
    }

    /** Whether a token sent with a request is the right one. */
    public tokenMatches(candidate: unknown): boolean {
        if (!this._digest) return true;
        if (typeof candidate !== 'string' || candidate.length > MAX_TOKEN) return false;
        return timingSafeEqual(digest(candidate), this._digest);
    }

    /** The token of a request: its `?token=`, its cookie, or an `Authorization: Bearer` header. */
    public requestToken(req: IncomingMessage, url: URL): string | undefined {
        const query = url.searchParams.get('token');
        if (query !== null) return query;
        const auth = req.headers.authorization;
        if (typeof auth === 'string' && auth.startsWith('Bearer ')) return auth.slice(7);
        for (const part of (req.headers.cookie ?? '').split(';')) {
            const [k, ...v] = part.trim().split('=');
            if (k === TOKEN_COOKIE) return decodeURIComponent(v.join('='));
        }
        return undefined;
    }

    /**
     * Why a request is refused, or undefined when it may proceed.
     * @param req the request
     * @param url its parsed URL
     */
    public refuse(req: IncomingMessage, url: URL): string | undefined {
        const host = req.headers.host ?? '';
        if (this._loopback && !this._hosts.has(host)) return `Host "${host.slice(0, 64)}" is not this server (use http://127.0.0.1:PORT/)`;
        const origin = req.headers.origin;
        if (origin !== undefined && origin !== `http://${host}`) return `a page of another origin (${origin.slice(0, 64)}) may not connect`;
        if (!this._digest) return undefined;
        if (this.tokenMatches(this.requestToken(req, url))) return undefined;
        return 'a token is required (open the URL the server printed, with its ?token=)';
    }
}

function digest(s: string): Buffer {
    return createHash('sha256').update(s).digest();
}
