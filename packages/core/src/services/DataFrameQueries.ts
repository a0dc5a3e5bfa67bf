import { DataFrameService } from './DataFrameService';
import { DataFrame } from '../data/DataFrame';
import { DataObject } from '../data/object/DataObject';
import { InvalidValueError } from '../utils/errors';

declare module './DataFrameService' {
    interface DataFrameService<T extends DataFrame = DataFrame> {
        /**
         * Store a frame under its own uid (upstream's name; the same as `insert(frame.uid, frame)`).
         * In the browser, part of the upstream add-on.
         * @throws InvalidValueError when `frame` is not a DataFrame
         */
        insertFrame(frame: T): Promise<T>;
        /**
         * The stored frames that hold an object (as source or among their objects), oldest first.
         * Reads every stored frame: for large stores keep a DataObjectService instead.
         * In the browser, part of the upstream add-on.
         */
        findByDataObject(object: DataObject | string): Promise<T[]>;
    }
}

DataFrameService.prototype.insertFrame = function <T extends DataFrame>(this: DataFrameService<T>, frame: T): Promise<T> {
    if (!(frame instanceof DataFrame)) throw new InvalidValueError(`insertFrame needs a DataFrame, got ${String(frame)}`);
    return this.insert(frame.uid, frame);
};

DataFrameService.prototype.findByDataObject = async function <T extends DataFrame>(
    this: DataFrameService<T>,
    object: DataObject | string,
): Promise<T[]> {
    const uid = typeof object === 'string' ? object : object?.uid;
    if (typeof uid !== 'string') throw new InvalidValueError('findByDataObject needs a data object or its uid');
    const frames = await this.findAll({}, { sort: [['createdTimestamp', 1]] });
    return frames.filter((f) => f.getObjects().some((o) => o.uid === uid));
};
