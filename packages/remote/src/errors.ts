import { OpenHPSError } from '@openhps/core';

/**
 * An error that happened at the remote end of a link (a node there rejected a pushed frame, a
 * service call failed) or in the link itself. `remoteName` is the class name of the remote error.
 */
export class RemoteError extends OpenHPSError {
    /** The class name of the error at the remote end (`NodeError`, ...), if it came from there. */
    public remoteName?: string;

    /**
     * @param message what happened
     * @param remoteName the class name of the remote error
     * @param cause the local cause, if any
     */
    constructor(message: string, remoteName?: string, cause?: unknown) {
        super(message, cause);
        this.remoteName = remoteName;
    }
}

/** A request that was not acknowledged within its timeout (after every retry). */
export class RemoteTimeoutError extends RemoteError {}

/** The link was closed while a request was waiting for its answer. */
export class RemoteClosedError extends RemoteError {}

/** The server refused the connection (a wrong or missing token). */
export class RemoteAuthError extends RemoteError {}

/**
 * An identifier (node uid, service name, endpoint id, MQTT prefix) that cannot go on the wire: it
 * contains topic syntax (`/ + # $`), NUL or control characters, or is empty or too long.
 *
 * @example
 * ```ts
 * new MQTTClient({ id: 'a/b' }); // throws RemoteIdentifierError: endpoint id "a/b" contains "/"
 * ```
 */
export class RemoteIdentifierError extends RemoteError {}

/**
 * A request was refused before it ran: the method is not exposed (services are read-only unless
 * writes are allowed) or the `authorize` hook said no. The remote end answers it; the local call
 * rejects with this error (`remoteName` is `RemoteForbiddenError`).
 */
export class RemoteForbiddenError extends RemoteError {}

/**
 * A limit was reached: too many requests waiting for their answers here (`maxPending`), or too
 * many pushes in flight at the remote end (`maxInFlight`). Nothing was executed; try again later.
 */
export class RemoteBusyError extends RemoteError {}

/**
 * An endpoint option out of its range (a negative `dedupBytes`, a `maxPending` of 0, a timeout
 * that is not a finite number of milliseconds). Thrown by the endpoint's constructor, naming the
 * option and the value given.
 *
 * @example
 * ```ts
 * new SocketClient({ url, dedupBytes: -1 }); // throws RemoteOptionError: dedupBytes must be a finite number >= 0 (got -1)
 * ```
 */
export class RemoteOptionError extends RemoteError {}
