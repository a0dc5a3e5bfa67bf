import { OpenHPSError } from '@openhps/core';

/** What went wrong, for code that reacts to a {@link ClusterError}. */
export type ClusterErrorCode =
    /** A frame without an object uid (no source object) cannot be routed to a partition. */
    | 'NO_OBJECT_UID'
    /** Options that cannot work (no url, zero partitions, a negative prefetch...). */
    | 'INVALID_OPTIONS'
    /** The broker cannot be reached, or went away while a publish waited for its confirm. */
    | 'CONNECTION'
    /** The broker refused the topology (the consistent-hash exchange plugin is not enabled...). */
    | 'TOPOLOGY'
    /** A message on a partition queue is not a serialised DataFrame. */
    | 'INVALID_MESSAGE'
    /** Used after close(). */
    | 'CLOSED';

/** An error of the cluster package, with a {@link ClusterErrorCode}. */
export class ClusterError extends OpenHPSError {
    constructor(
        /** Why. */
        public readonly code: ClusterErrorCode,
        message: string,
        cause?: unknown,
    ) {
        super(message, cause);
    }
}
