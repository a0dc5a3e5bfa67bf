import { OpenHPSError } from '../utils/OpenHPSError';

/**
 * A node of a deserialised model was used without a function it needs: documents never carry
 * code, so a node's callbacks (a CallbackNode's function, ...) are not serialised. The message
 * names the node and how to give the function back
 * (`ModelSerializer.deserialize(json, { callbacks: { [nodeUID]: fn } })`).
 */
export class MissingFunctionError extends OpenHPSError {
    constructor(
        message: string,
        /** The uid of the node that lacks the function. */
        public readonly nodeUID: string,
        /** The property of the node that held it (e.g. `pushCallback`). */
        public readonly property: string,
    ) {
        super(message);
    }
}
