import { SinkNode, SinkNodeOptions } from '../SinkNode';
import { DataFrame } from '../../data/DataFrame';
import { DataSerializer } from '../../serialization/DataSerializer';
import { InvalidValueError } from '../../utils/errors';

/**
 * A sink that logs every frame, serialised. Without a logger function it goes to the model's
 * logger at level `debug` (silent with the default logger; set one with `ModelBuilder.withLogger`),
 * so a library never writes frames to stdout on its own.
 *
 * @throws {InvalidValueError} When `logger` is given but is not a function
 *
 * @example
 * ```ts
 * .to(new LoggingSinkNode((frame) => console.log(JSON.stringify(frame))))
 * ModelBuilder.create().withLogger((level, message, data) => ...).from().to(new LoggingSinkNode())
 * ```
 */
export class LoggingSinkNode<In extends DataFrame = DataFrame> extends SinkNode<In> {
    protected logger: (data: unknown) => void;

    constructor(logger?: (data: unknown) => void, options: SinkNodeOptions = {}) {
        super(options);
        if (logger !== undefined && typeof logger !== 'function') {
            throw new InvalidValueError(`LoggingSinkNode takes a logger function (or none), got ${typeof logger}`);
        }
        this.logger =
            logger ??
            ((data) => {
                const uid = (data as { uid?: string } | undefined)?.uid;
                this.model?.logger('debug', `Frame ${uid ?? ''} reached ${this.name}`, data);
            });
    }

    public onPush(frame: In | In[]): void {
        this.logger(DataSerializer.serialize(frame));
    }
}
