import { OpenHPSError } from './OpenHPSError';

/** A push or pull received something that is not a valid frame (undefined, not a DataFrame, no source). */
export class InvalidFrameError extends OpenHPSError {}

/** A node failed while handling a frame. Carries the node and frame that were involved. */
export class NodeError extends OpenHPSError {
    constructor(
        message: string,
        /** The uid of the node where the error happened. */
        public readonly nodeUID: string,
        /** The uid of the frame that was being handled, if any. */
        public readonly frameUID?: string,
        cause?: unknown,
    ) {
        super(message, cause);
    }
}

/** The graph given to a builder cannot be built (unknown names, endless cycles, dangling nodes). */
export class GraphValidationError extends OpenHPSError {}

/** A node or user asked for a service that the model does not have. */
export class ServiceNotFoundError extends OpenHPSError {}

/** A node's queue overflowed under the `reject` overflow policy. */
export class BackpressureError extends OpenHPSError {}

/** A data service query used an operator or shape that is not supported. */
export class QueryError extends OpenHPSError {}

/** A value (a coordinate, a duration, an option) is outside what is allowed. */
export class InvalidValueError extends OpenHPSError {}

/** The model (or node) was used after `destroy()`. */
export class DestroyedError extends OpenHPSError {}

/** No position could be had in time (LocationBasedService), or the object has none. */
export class PositionUnavailableError extends OpenHPSError {}

/** A state estimator received a frame from a source it has no input configuration for. */
export class UnknownSourceError extends OpenHPSError {}
